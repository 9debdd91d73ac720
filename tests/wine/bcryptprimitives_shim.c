/* Test-only stand-in for bcryptprimitives.dll under Wine 8, which lacks ProcessPrng (Rust's
 * Windows standard library imports it; Windows 10 and later have it). It forwards to
 * RtlGenRandom (advapi32's SystemFunction036). Never shipped in an FMU. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
