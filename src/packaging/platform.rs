//! The FMI 2.0 `binaries/<platform>` layout (and its FMI 3.0 platform tuples) and the
//! libraries one packaging run ships.

use super::{GenerationTime, PackageError};

/// Platform directory and shared-library naming of the FMI 2.0 `binaries/` layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Platform {
    /// `binaries/<dir>`, e.g. `linux64`.
    pub dir: &'static str,
    /// File name prefix cargo gives a cdylib (`lib` on Unix).
    pub lib_prefix: &'static str,
    /// Shared-library extension without the dot, e.g. `so`.
    pub lib_ext: &'static str,
}

/// `binaries/linux64/<id>.so`.
pub const LINUX64: Platform = Platform {
    dir: "linux64",
    lib_prefix: "lib",
    lib_ext: "so",
};
/// `binaries/win64/<id>.dll`.
pub const WIN64: Platform = Platform {
    dir: "win64",
    lib_prefix: "",
    lib_ext: "dll",
};
/// `binaries/darwin64/<id>.dylib` (one universal x86_64 + arm64 binary).
pub const DARWIN64: Platform = Platform {
    dir: "darwin64",
    lib_prefix: "lib",
    lib_ext: "dylib",
};
/// Every platform FMUs are shipped for, in archive order.
pub const PLATFORMS: [Platform; 3] = [LINUX64, WIN64, DARWIN64];

impl Platform {
    /// The FMI 3.0 `binaries/<tuple>` directories this platform's library goes into: the
    /// universal darwin dylib serves both Mac architectures, so it goes into both.
    pub fn fmi3_dirs(self) -> &'static [&'static str] {
        match self.dir {
            "win64" => &["x86_64-windows"],
            "darwin64" => &["x86_64-darwin", "aarch64-darwin"],
            _ => &["x86_64-linux"],
        }
    }
}

/// The platform this crate is compiled for.
pub fn platform() -> Platform {
    if cfg!(target_os = "windows") {
        WIN64
    } else if cfg!(target_os = "macos") {
        DARWIN64
    } else {
        LINUX64
    }
}

/// File name cargo gives this crate's cdylib, e.g. `libcorobot_safety.so`.
pub fn cdylib_file_name() -> String {
    let p = platform();
    format!("{}corobot_safety.{}", p.lib_prefix, p.lib_ext)
}

/// What one packaging run puts into every FMU besides its own model: one library per
/// platform and the generation time.
#[derive(Clone, Debug)]
pub struct Shipment {
    /// The cdylib of each platform, at most one per platform.
    pub libs: Vec<(Platform, Vec<u8>)>,
    /// `generationDateAndTime` of every modelDescription.xml.
    pub generated_at: GenerationTime,
}

impl Shipment {
    /// Check the libraries (at least one, one per platform) and sort them by [`PLATFORMS`].
    pub fn new(
        mut libs: Vec<(Platform, Vec<u8>)>,
        generated_at: GenerationTime,
    ) -> Result<Self, PackageError> {
        if libs.is_empty() {
            return Err(PackageError::NoLibrary);
        }
        let rank = |p: &Platform| PLATFORMS.iter().position(|q| q == p);
        libs.sort_by_key(|(p, _)| rank(p));
        if let Some(pair) = libs.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(PackageError::DuplicatePlatform(pair[0].0.dir));
        }
        Ok(Shipment { libs, generated_at })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shipment_needs_one_library_per_platform() {
        let t = GenerationTime { epoch_seconds: 0 };
        assert!(matches!(
            Shipment::new(vec![], t),
            Err(PackageError::NoLibrary)
        ));
        let twice = vec![(DARWIN64, vec![1]), (LINUX64, vec![2]), (DARWIN64, vec![3])];
        assert!(matches!(
            Shipment::new(twice, t),
            Err(PackageError::DuplicatePlatform("darwin64"))
        ));
    }
}
