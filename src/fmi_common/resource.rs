//! `fmuResourceLocation` URIs (RFC 8089 `file:` URIs) to local directories.

use std::path::PathBuf;

use thiserror::Error;

/// Why a resource location could not be turned into a local directory.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ResourceUriError {
    /// Not a `file:` URI (nor an absolute path).
    #[error("resource location '{0}' is not a file: URI")]
    NotFileUri(String),
    /// A `file://host/...` URI naming another machine.
    #[error("resource location '{0}' names a remote host")]
    RemoteHost(String),
    /// A `%` not followed by two hex digits.
    #[error("resource location '{0}' has an invalid percent escape")]
    BadEscape(String),
    /// The decoded path is not valid text on a platform that needs it.
    #[error("resource location '{0}' does not decode to a valid path")]
    NotAPath(String),
}

/// The local directory a resource location names: `file:///dir`, `file:/dir`,
/// `file://localhost/dir` (percent-decoded, trailing slash allowed; on Windows `file:///C:/dir`).
/// An absolute path without scheme is accepted too, as some importers pass one.
pub fn resource_dir_from_uri(uri: &str) -> Result<PathBuf, ResourceUriError> {
    let path = match strip_scheme(uri) {
        Some(rest) => file_uri_path(uri, rest)?,
        None if uri.starts_with('/') => uri,
        None => return Err(ResourceUriError::NotFileUri(uri.to_owned())),
    };
    let bytes = percent_decode(path).ok_or_else(|| ResourceUriError::BadEscape(uri.to_owned()))?;
    bytes_to_path(windows_drive(bytes)).ok_or_else(|| ResourceUriError::NotAPath(uri.to_owned()))
}

fn strip_scheme(uri: &str) -> Option<&str> {
    let head = uri.get(..5)?;
    head.eq_ignore_ascii_case("file:").then(|| &uri[5..])
}

/// The path part after `file:`: `//authority/path` or `/path`.
fn file_uri_path<'a>(uri: &str, rest: &'a str) -> Result<&'a str, ResourceUriError> {
    let Some(after_slashes) = rest.strip_prefix("//") else {
        return if rest.starts_with('/') {
            Ok(rest)
        } else {
            Err(ResourceUriError::NotFileUri(uri.to_owned()))
        };
    };
    let split = after_slashes.find('/').unwrap_or(after_slashes.len());
    let (host, path) = after_slashes.split_at(split);
    if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
        return Err(ResourceUriError::RemoteHost(uri.to_owned()));
    }
    if path.is_empty() {
        return Err(ResourceUriError::NotFileUri(uri.to_owned()));
    }
    Ok(path)
}

fn percent_decode(text: &str) -> Option<Vec<u8>> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = text.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(out)
}

/// `/C:/dir` names the drive path `C:/dir` on Windows; elsewhere the bytes are kept.
fn windows_drive(bytes: Vec<u8>) -> Vec<u8> {
    let is_drive =
        bytes.len() >= 3 && bytes[0] == b'/' && bytes[1].is_ascii_alphabetic() && bytes[2] == b':';
    if cfg!(windows) && is_drive {
        bytes[1..].to_vec()
    } else {
        bytes
    }
}

#[cfg(unix)]
fn bytes_to_path(bytes: Vec<u8>) -> Option<PathBuf> {
    use std::os::unix::ffi::OsStringExt;
    Some(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
}

#[cfg(not(unix))]
fn bytes_to_path(bytes: Vec<u8>) -> Option<PathBuf> {
    String::from_utf8(bytes).ok().map(PathBuf::from)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(uri: &str) -> PathBuf {
        resource_dir_from_uri(uri).unwrap_or_else(|e| panic!("{uri}: {e}"))
    }

    #[test]
    fn accepts_the_spellings_importers_use() {
        let expected = PathBuf::from("/tmp/fmu x/resources");
        for uri in [
            "file:///tmp/fmu%20x/resources",
            "file:///tmp/fmu%20x/resources/",
            "file:/tmp/fmu%20x/resources",
            "file://localhost/tmp/fmu%20x/resources",
            "FILE://LocalHost/tmp/fmu%20x/resources",
            "/tmp/fmu x/resources",
        ] {
            // A trailing slash is a path component boundary, not part of a name.
            assert_eq!(
                dir(uri).components().collect::<Vec<_>>(),
                expected.components().collect::<Vec<_>>(),
                "{uri}"
            );
            assert_eq!(
                dir(uri).join("config.json"),
                expected.join("config.json"),
                "{uri}"
            );
        }
    }

    #[test]
    fn decodes_every_escape_including_utf8() {
        assert_eq!(
            dir("file:///a%25b/%C3%A9t%c3%a9"),
            PathBuf::from("/a%b/été")
        );
    }

    #[test]
    fn rejects_what_is_not_a_local_file_uri() {
        assert!(matches!(
            resource_dir_from_uri("file://server/share"),
            Err(ResourceUriError::RemoteHost(_))
        ));
        for uri in ["http://x/y", "relative/dir", "", "file:relative", "file://"] {
            assert!(
                matches!(
                    resource_dir_from_uri(uri),
                    Err(ResourceUriError::NotFileUri(_))
                ),
                "{uri}"
            );
        }
        for uri in ["file:///a%2", "file:///a%zz", "file:///a%"] {
            assert!(
                matches!(
                    resource_dir_from_uri(uri),
                    Err(ResourceUriError::BadEscape(_))
                ),
                "{uri}"
            );
        }
    }
}
