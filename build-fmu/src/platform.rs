//! The platforms an FMU carries binaries for, and how each FMI version spells their folders.

/// One `binaries/<platform>/` directory of an FMU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Platform {
    /// x86_64 Linux, linked against glibc 2.17.
    Linux64,
    /// x86_64 Windows (GNU ABI, linked by MinGW-w64 gcc).
    Win64,
    /// macOS, one universal Mach-O with x86_64 and arm64.
    Darwin64,
}

impl Platform {
    pub const ALL: [Platform; 3] = [Platform::Linux64, Platform::Win64, Platform::Darwin64];

    /// The FMI 2.0 platform directory name.
    pub fn dir(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
        }
    }

    /// FMI 3.0's platform tuples of this platform's libraries (darwin64's universal library is two
    /// thin ones there).
    pub fn fmi3_dirs(self) -> &'static [&'static str] {
        match self {
            Platform::Linux64 => &["x86_64-linux"],
            Platform::Win64 => &["x86_64-windows"],
            Platform::Darwin64 => &["x86_64-darwin", "aarch64-darwin"],
        }
    }

    /// The shared library's file name inside `binaries/<dir>/` (both versions: the modelIdentifier).
    pub fn library_file(self, model_identifier: &str) -> String {
        let ext = match self {
            Platform::Linux64 => "so",
            Platform::Win64 => "dll",
            Platform::Darwin64 => "dylib",
        };
        format!("{model_identifier}.{ext}")
    }

    /// Parses a comma-separated list such as `linux64,win64`.
    pub fn parse_list(text: &str) -> Result<Vec<Platform>, String> {
        text.split(',')
            .map(|name| {
                Platform::ALL
                    .into_iter()
                    .find(|p| p.dir() == name.trim())
                    .ok_or_else(|| format!("unknown platform {name:?} (linux64, win64 or darwin64)"))
            })
            .collect()
    }
}
