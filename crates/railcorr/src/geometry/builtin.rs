//! The profiles the engine knows by name, embedded in the binary so that it needs no files at
//! run time: `"S1002"` (wheel) and `"UIC60"` (rail, canted 1:40) — the Manchester contact
//! benchmark files of the open-source CONTACT program (E.A.H. Vollebregt, Vtech CMCC; Apache
//! License 2.0; see `data/profiles/README.md`) — and `"LMA"` (wheel) and `"CHN60"` (rail), built
//! from their arc definitions (`profile_arcs`); and the loading of a profile by name or file.

use crate::geometry::profile_arcs;
use crate::geometry::profiles::{Profile, ProfileError, ProfileKind};

/// The S1002 wheel of the Manchester contact benchmark (CONTACT `examples/`, Apache-2.0).
const S1002_PRW: &str = include_str!("../../../../data/profiles/MBench_S1002_v3.prw");
/// The UIC60 rail, canted 1:40, of the Manchester contact benchmark (CONTACT `examples/`, Apache-2.0).
const UIC60_PRR: &str = include_str!("../../../../data/profiles/MBench_UIC60_v3.prr");

/// Names of the built-in profiles: wheels S1002, LMA; rails UIC60, CHN60.
pub const BUILTIN_NAMES: [&str; 4] = ["S1002", "LMA", "UIC60", "CHN60"];

/// Attribution of the built-in profiles, written into results.
pub const BUILTIN_ATTRIBUTION: &str = "S1002 wheel and UIC60 rail (canted 1:40) of the Manchester \
contact benchmark (Shackleton & Iwnicki, VSD 46, 2008), files MBench_S1002_v3.prw and \
MBench_UIC60_v3.prr from the open-source CONTACT program (E.A.H. Vollebregt, Vtech CMCC), Apache \
License 2.0; substituted for the paper's LM wheel and Chinese 60 kg/m rail, whose coordinates are \
not published";

impl Profile {
    /// A built-in profile by name ([`BUILTIN_NAMES`]; case-insensitive), or None.
    pub fn builtin(name: &str) -> Option<Self> {
        match name.to_ascii_uppercase().as_str() {
            "LMA" => profile_arcs::lma().build().ok(),
            "CHN60" => profile_arcs::chn60().build().ok(),
            "S1002" => {
                let mut p = Self::from_simpack_str("S1002", S1002_PRW).ok()?;
                p.name = "S1002".into();
                p.source = BUILTIN_ATTRIBUTION.into();
                // EN 13715: the tape line of S1002 is 70 mm from the flange back; the file's
                // first point (69.61 mm) is on the rounded corner, not the face.
                p.flange_back_y = -0.070;
                Some(p)
            }
            "UIC60" => {
                let mut p = Self::from_simpack_str("UIC60", UIC60_PRR).ok()?;
                p.name = "UIC60".into();
                p.source = BUILTIN_ATTRIBUTION.into();
                // The file's comment: "already canted" (1:40, the benchmark's inclination).
                p.built_in_inclination = 1.0 / 40.0;
                Some(p)
            }
            _ => None,
        }
    }

    /// A built-in profile name or a file path: `.prw`/`.prr` (or any file with a SIMPACK header)
    /// read as SIMPACK, anything else as two columns in mm of the expected kind.
    pub fn load(name_or_path: &str, expected: ProfileKind) -> Result<Self, ProfileError> {
        let what = match expected {
            ProfileKind::Wheel => "wheel",
            ProfileKind::Rail => "rail",
        };
        let p = if let Some(p) = Self::builtin(name_or_path) {
            p
        } else {
            let text = std::fs::read_to_string(name_or_path).map_err(|e| {
                ProfileError::new(format!(
                    "{what} profile \"{name_or_path}\": not a built-in name ({}) and the file cannot be read ({e})",
                    BUILTIN_NAMES.map(|n| format!("\"{n}\"")).join(", ")
                ))
            })?;
            let lower = name_or_path.to_ascii_lowercase();
            if lower.ends_with(".prw") || lower.ends_with(".prr") || text.contains("header.begin") {
                Self::from_simpack_str(name_or_path, &text)?
            } else {
                Self::from_two_columns_str(name_or_path, expected, &text)?
            }
        };
        if p.kind != expected {
            return Err(ProfileError::new(format!(
                "{what} profile \"{name_or_path}\": the file is a {} profile",
                match p.kind {
                    ProfileKind::Wheel => "wheel",
                    ProfileKind::Rail => "rail",
                }
            )));
        }
        Ok(p)
    }
}
