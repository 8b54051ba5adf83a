//! The creep-force law the dynamics uses (`contact.creep_model`), chosen once per run: the
//! paper's Shen–Hedrick–Elkins, Kalker's FASTSIM on the Hertz ellipse, or Kalker's exact theory
//! tabulated by railcorr's own rolling-contact solver (as Kalker's USETAB). All three take the
//! same [`CreepPatch`] in the same conventions and return [`CreepForces`].

use crate::creep::fastsim::Fastsim;
use crate::creep::patch::{CreepForceError, CreepForceLaw, CreepForces, CreepPatch};
use crate::creep::she::ShenHedrickElkins;
use crate::creep::table::CreepTable;
use crate::Scenario;
use std::sync::Arc;

/// The tangential-force model of the dynamics (`contact.creep_model`), built once per run and
/// called once per loaded contact patch per time step ([`CreepForceLaw::forces`]: no allocation,
/// deterministic; the model is `Send + Sync` and cheap to clone).
#[derive(Debug, Clone)]
pub enum CreepModel {
    /// `"shen-hedrick-elkins"`: [`ShenHedrickElkins`] (the paper's [29]).
    ShenHedrickElkins,
    /// `"fastsim"`: [`Fastsim`] with `Fastsim::MX` x `Fastsim::MY` elements.
    Fastsim(Fastsim),
    /// `"kalker-table"`: [`CreepTable`], Kalker's exact theory tabulated (as USETAB).
    KalkerTable(Arc<CreepTable>),
}

impl CreepModel {
    /// The model named by the scenario's `contact.creep_model`. `"kalker-table"` loads the table
    /// for the scenario's Poisson's ratio from the disk cache, or builds it (about a minute on
    /// two cores) and caches it: see [`CreepTable::cached`].
    pub fn from_scenario(sc: &Scenario) -> Result<CreepModel, CreepForceError> {
        Self::from_name(&sc.contact.creep_model, sc.contact.poisson)
    }

    /// The model of this name (`poisson` nu, -, for the table).
    pub fn from_name(name: &str, poisson: f64) -> Result<CreepModel, CreepForceError> {
        match name {
            "shen-hedrick-elkins" => Ok(CreepModel::ShenHedrickElkins),
            "fastsim" => Ok(CreepModel::Fastsim(Fastsim::new(Fastsim::MX, Fastsim::MY)?)),
            "kalker-table" => Ok(CreepModel::KalkerTable(Arc::new(CreepTable::cached(
                poisson,
            )?))),
            other => Err(CreepForceError::new(format!(
                "contact.creep_model = \"{other}\" (-): allowed \"shen-hedrick-elkins\", \
                 \"fastsim\", \"kalker-table\""
            ))),
        }
    }

    /// The scenario name of the model.
    pub fn name(&self) -> &'static str {
        match self {
            CreepModel::ShenHedrickElkins => "shen-hedrick-elkins",
            CreepModel::Fastsim(_) => "fastsim",
            CreepModel::KalkerTable(_) => "kalker-table",
        }
    }

    /// One line for the result file: the model, its discretisation, and for the table where it
    /// came from (built in how many seconds, or loaded from which file).
    pub fn describe(&self) -> String {
        match self {
            CreepModel::ShenHedrickElkins => {
                "shen-hedrick-elkins (Shen, Hedrick & Elkins 1983; Kalker's C_ij, Table E3)".into()
            }
            CreepModel::Fastsim(f) => format!(
                "fastsim (Kalker 1982; {} x {} elements on the Hertz ellipse)",
                f.elements().0,
                f.elements().1
            ),
            CreepModel::KalkerTable(t) => format!("kalker-table ({})", t.describe()),
        }
    }
}

impl CreepForceLaw for CreepModel {
    /// The model's forces at one patch (the time-loop call: no allocation).
    #[inline]
    fn forces(&self, p: &CreepPatch) -> CreepForces {
        match self {
            CreepModel::ShenHedrickElkins => ShenHedrickElkins.forces(p),
            CreepModel::Fastsim(f) => f.forces(p),
            CreepModel::KalkerTable(t) => t.forces(p),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn models_are_send_sync_and_named() {
        fn send_sync<T: Send + Sync>() {}
        send_sync::<CreepModel>();
        for name in ["shen-hedrick-elkins", "fastsim"] {
            assert_eq!(CreepModel::from_name(name, 0.3).unwrap().name(), name);
        }
        let e = CreepModel::from_name("polach", 0.3).unwrap_err();
        assert!(
            e.message.starts_with("contact.creep_model = \"polach\""),
            "{}",
            e.message
        );
        assert!(Fastsim::new(1, 10).is_err());
    }
}
