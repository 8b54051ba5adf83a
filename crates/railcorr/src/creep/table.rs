//! The Hertzian creep-force law of Kalker's exact theory, tabulated once by railcorr's own
//! steady rolling-contact solver (`crate::rolling_contact`, Kalker's variational theory as in
//! CONTACT) — the approach of Kalker's USETAB: J.J. Kalker, "Book of tables for the Hertzian
//! creep-force law", in I. Zobory (ed.), Proc. 2nd Mini Conference on Contact Mechanics and Wear
//! of Wheel/Rail Systems, Budapest, 1996, pp. 11–20; the table generator of Vollebregt's CONTACT,
//! `src/usetab_table.f90` (github.com/eve70a/CONTACT).
//!
//! **Similarity.** For quasi-identical bodies (K = 0), Hertzian pressure and Coulomb friction
//! (f' = f = mu), steady rolling in coordinates scaled by `c = sqrt(a b)` with tractions scaled
//! by `mu p0` depends only on `a/b`, `nu` and the normalised creepages — USETAB's
//! `xi' = G c^2 C11 xi / (3 mu N)`, `eta' = G c^2 C22 eta / (3 mu N)`,
//! `psi' = G c^3 C23 phi / (mu N)` — and gives `Fx/(mu N)`, `Fy/(mu N)`, `Mz/(mu N c)`. In these
//! variables the linear theory reads `Fx/(mu N) = -3 xi'`, `Fy/(mu N) = -3 eta' - psi'`, and
//! saturation begins near `xi', eta' ~ 1` for any load, modulus and friction. The table is
//! therefore built once per (nu, solver resolution, program version, source of the code that
//! computes it) and cached on disk.
//! USETAB normalises with Kalker's C_ij of Table E3; we use the same form with the solver's own
//! linear coefficients K_ij, computed at each a/b node (small-creepage solves, extrapolated to
//! zero creepage) and interpolated in a/b like the table: a normalisation that is smooth in
//! a/b (Table E3's is piecewise linear), defined beyond Table E3's 0.1 <= a/b <= 10 (flange
//! contacts reach a/b ~ 23), and exact for the table's small-creepage limit.
//!
//! **Symmetries** (exact for the Hertz problem on a centred grid): reversing all creepages
//! reverses all three results; mirroring y gives `(xi, -eta, -phi) -> (Fx, -Fy, -Mz)`; together
//! `(-xi, eta, phi) -> (-Fx, Fy, Mz)`. The table covers `xi' >= 0`, `eta' >= 0`, any `psi'`.
//!
//! **Nodes and interpolation** (ours; USETAB tabulates a Cartesian grid of compactified
//! `xi', eta', psi'`): spherical coordinates of `v = (xi', eta', w psi'/3)`, `w = sqrt(1 +
//! (K33/K23)^2)` — whose three components weigh alike in the linear forces and spin moment —
//! with the radius compactified as CONTACT's table does,
//! `t = |v|` for `|v| <= 1`, `t = 2 - 1/|v|` beyond (t = 2: full slip, solved at |v| = 1e6), the
//! azimuth `alpha = atan2(eta', xi')` in [0, pi/2] and the elevation `beta = atan2(w psi'/3,
//! |(xi', eta')|)` in [-pi/2, pi/2]; and `ln(a/b)` in [ln(1/30), ln 30] (clamped outside).
//! Each node is uniform in its coordinate. The nodes hold `G = F (1 + 1/|v|)`, which tends to the
//! linear theory as |v| -> 0 (the t = 0 nodes hold it, from the table's own coefficients) and
//! to the full-slip forces as |v| -> infinity, smoothly (C1 at t = 1); the lookup is 4-point
//! Lagrange (cubic) interpolation of G in each of the four coordinates (one-sided at the ends:
//! 256 nodes, no allocation), then `F = G |v|/(1 + |v|)`, with |(Fx, Fy)| capped at mu N (the
//! cubic can overshoot the Coulomb bound by ~1 % near full slip).
//! Spherical rather than Cartesian nodes because full slip is then one smooth surface (t = 2)
//! instead of ill-defined corners where two creepages are infinite.
//!
//! **Solves.** Each node is a steady solve of the Hertz problem (`Grid::hertz_gap`, `Motion::
//! Steady`) on a grid of `(n+2) x (n+2)` elements whose inner `n x n` cover the ellipse's
//! bounding box (one free element each side, as CONTACT's USETAB), at two resolutions `n1`,
//! `n2 = 2 n1`, extrapolated as `F = (h1 F2 - h2 F1)/(h1 - h2)`, `h = 1/n`: steady rolling with
//! Kalker's difference scheme is first order in the element size (docs/validation.md "Creep
//! forces"). The solves take the spin's rigid slip at the midpoint of the step (spin offset
//! 1/2, not the solver's default 1/6 of CONTACT: see [`SPIN_OFFSET`]); the offset is part of the
//! table's identity (a table built with another offset is rebuilt, not reused).
//!
//! **Cache.** One file per table in `$RAILCORR_CACHE`, else `$XDG_CACHE_HOME/railcorr`, else
//! `~/.cache/railcorr`: a text header saying what it is (format, program version, code hash
//! ([`TABLE_CODE_HASH`]), theory, nu,
//! resolution, nodes, tolerance, checksum, build time), then the values as little-endian f64.
//! Written to a temporary file and renamed (atomic); a file whose header differs from the one
//! expected, whose length is wrong or whose checksum fails is rebuilt, never trusted.

use crate::creep::patch::{
    kalker_linear, saturation_ratio, CreepForceError, CreepForceLaw, CreepForces, CreepPatch,
};
use crate::rolling_contact::hertz;
use crate::rolling_contact::{
    ContactProblem, ContactSolution, ContactSolver, Friction, Grid, Material, Method, Motion,
    NormalCondition, Settings,
};
use rayon::prelude::*;
use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Version of the table's definition (nodes, solves, file layout): bump when any changes.
pub const FORMAT_VERSION: u32 = 1;

/// Hash of the source of the code the table's values come from (the rolling-contact solver,
/// Hertz, this module and the patch types; `build.rs`): part of the table's identity and file
/// name, so that a table computed by other code is rebuilt, never reused.
pub const TABLE_CODE_HASH: &str = env!("RAILCORR_TABLE_CODE_HASH");
/// Range of a/b covered by the nodes (clamped outside). Wider than Kalker's Table E3: flange
/// contacts of S1002 on UIC60 reach a/b ~ 23 (docs/validation.md "Creep forces").
pub const ASPECT_RANGE: (f64, f64) = (1.0 / 30.0, 30.0);
/// Range of a/b of Kalker's coefficients (`hertz::kalker_coefficients`, Table E3): outside it
/// the normalisation uses the coefficients at the nearer end, as `contact_geometry` does.
pub const KALKER_RANGE: (f64, f64) = (0.1, 10.0);
/// |v| at which the full-slip nodes (t = 2) are solved.
pub const RADIAL_INFINITY: f64 = 1e6;

/// Fraction of the rolling step at which the solves take the spin's rigid slip
/// (`Settings::spin_offset`, -): the midpoint 1/2. With the solver's default 1/6 (CONTACT's
/// discretisation) the standard table failed its validation against direct solves
/// (`standard_table_matches_direct_solves_at_random_points`: max |error| Fy/(mu N) 0.036 against
/// the bound 0.03; docs/validation.md "Creep forces"), so the table keeps 1/2 until its nodes
/// are refined. Its Richardson extrapolation removes most of the offset's effect (the
/// extrapolated C23 of the two offsets agree to 0.1 %).
pub const SPIN_OFFSET: f64 = 0.5;

/// The identity line and file-name part of the spin offset; empty for 1/2, the offset of the
/// tables written before it was part of the identity (their files stay valid).
fn spin_key() -> (String, String) {
    if SPIN_OFFSET == 0.5 {
        (String::new(), String::new())
    } else {
        (
            format!(
                "spin offset = {SPIN_OFFSET} (bits {:016x}) (fraction of the rolling step at \
                 which the spin's rigid slip is taken)\n",
                SPIN_OFFSET.to_bits()
            ),
            format!("-spin{:016x}", SPIN_OFFSET.to_bits()),
        )
    }
}

/// What a table is: the material, the solver's resolution and the nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableSpec {
    /// nu, Poisson's ratio of both bodies (-).
    pub poisson: f64,
    /// Elements across the ellipse of the two grids of the Richardson extrapolation (n1 < n2).
    pub resolution: (usize, usize),
    /// Nodes in ln(a/b), t, alpha, beta (each >= 4).
    pub nodes: [usize; 4],
    /// Relative tolerance of the normal and tangential solves (-).
    pub tolerance: f64,
}

impl TableSpec {
    /// The table the dynamics uses (`contact.creep_model = "kalker-table"`): Richardson from
    /// 10 and 20 elements across the ellipse; 15 x 17 x 7 x 13 nodes (a/b from 1/30 to 30,
    /// ratio 1.63 between nodes; t in steps of 1/8; angles in steps of 15 degrees). Accuracy
    /// and build time in docs/validation.md and docs/performance.md ("Creep forces").
    pub fn standard(poisson: f64) -> TableSpec {
        TableSpec {
            poisson,
            resolution: (10, 20),
            nodes: [15, 17, 7, 13],
            tolerance: 1e-6,
        }
    }

    fn validate(&self) -> Result<(), CreepForceError> {
        if !(self.poisson.is_finite() && (0.0..0.5).contains(&self.poisson)) {
            return Err(CreepForceError::new(format!(
                "contact.poisson = {} (-): the creep-force table needs 0 <= nu < 0.5",
                self.poisson
            )));
        }
        let (n1, n2) = self.resolution;
        if !(4..=200).contains(&n1) || n2 <= n1 || n2 > 400 {
            return Err(CreepForceError::new(format!(
                "creep-force table resolution = ({n1}, {n2}) elements: need 4 <= n1 < n2 <= 400"
            )));
        }
        if let Some(n) = self.nodes.iter().find(|n| !(4..=200).contains(*n)) {
            return Err(CreepForceError::new(format!(
                "creep-force table nodes = {n} on one axis: allowed 4 to 200"
            )));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1e-2) {
            return Err(CreepForceError::new(format!(
                "creep-force table tolerance = {} (-): allowed 0 < tol < 0.01",
                self.tolerance
            )));
        }
        Ok(())
    }

    /// The header lines that identify the table (everything but checksum and build time).
    fn identity(&self) -> String {
        let [na, nt, nz, ne] = self.nodes;
        format!(
            "railcorr creep-force table\n\
             format = {FORMAT_VERSION}\n\
             program = railcorr {}\n\
             code = {}\n\
             theory = Kalker exact steady rolling (rolling_contact::ContactSolver), Hertz \
             ellipse, quasi-identical bodies, Coulomb f' = f\n\
             poisson = {} (bits {:016x})\n\
             resolution = {} {} (elements across the ellipse; Richardson, first order)\n\
             tolerance = {:e}\n\
             {}nodes = ln(a/b) {na} in [ln {}, ln {}], t {nt} in [0, 2], alpha {nz} in [0, pi/2], \
             beta {ne} in [-pi/2, pi/2]; v = (xi', eta', sqrt(1 + \
             (K33/K23)^2) psi'/3) with the table's own K_ij, t = |v| or 2 - 1/|v|, full slip at \
             |v| = {:e}\n\
             values = {} little-endian f64: K11, K22, K23, K33, K32 of each a/b node, then for \
             each node (ln a/b, beta, alpha, t) G = F (1 + 1/|v|) of F = Fx/(mu N), Fy/(mu N), \
             Mz/(mu N c) (t = 0: the linear theory of K)\n",
            crate::VERSION,
            TABLE_CODE_HASH,
            self.poisson,
            self.poisson.to_bits(),
            self.resolution.0,
            self.resolution.1,
            self.tolerance,
            spin_key().0,
            ASPECT_RANGE.0,
            ASPECT_RANGE.1,
            RADIAL_INFINITY,
            self.len(),
        )
    }

    /// Number of stored values: 4 coefficients per a/b node, then 3 per node.
    fn len(&self) -> usize {
        NK * self.nodes[0] + 3 * self.nodes.iter().product::<usize>()
    }

    /// The cache file's name for this table.
    pub fn file_name(&self) -> String {
        let [na, nt, nz, ne] = self.nodes;
        format!(
            "kalker-creep-table-v{FORMAT_VERSION}-railcorr{}-code{TABLE_CODE_HASH}-nu{:016x}-n{}-{}-{na}x{nt}x{nz}x{ne}-tol{:e}{}.bin",
            crate::VERSION,
            self.poisson.to_bits(),
            self.resolution.0,
            self.resolution.1,
            self.tolerance,
            spin_key().1
        )
    }
}

/// Where the table came from.
#[derive(Debug, Clone, PartialEq)]
pub enum TableSource {
    /// Built in this process, in `seconds` (wall clock); `cache` says where it was written or
    /// why not.
    Built { seconds: f64, cache: String },
    /// Read from this file; it had been built in `build_seconds`.
    Loaded { path: PathBuf, build_seconds: f64 },
}

/// Weight of the spin in the table's coordinates, `w = sqrt(1 + (C33/C23)^2)` at a/b: the
/// linear spin moment is `Mz/(mu N c) = 3 (C23/C22) eta' - (C33/C23) psi'` and the lateral force
/// `Fy/(mu N) = -3 eta' - psi'`, so where C33/C23 is large (17 at a/b = 0.1) the moment
/// saturates at psi' ~ C23/C33, far below the psi' ~ 1 at which the force does; the weight
/// makes the spin coordinate measure the larger of the two responses, smoothly in a/b (a kink
/// of the coordinates in a/b would spoil the cubic interpolation across it).
#[inline]
fn spin_weight(c: &[f64]) -> f64 {
    (c[3] / c[2]).hypot(1.0)
}

/// Radius |v| at the radial coordinate t (0..=2): `|v| = t` on [0, 1], `1/(2 - t)` beyond (C1
/// at t = 1; CONTACT's compactification), full slip at t = 2. Linear at 0, so that the cubic
/// interpolation is exact for the linear theory and its first correction.
fn radius_at(t: f64) -> f64 {
    if t <= 1.0 {
        t
    } else if t < 2.0 {
        1.0 / (2.0 - t)
    } else {
        RADIAL_INFINITY
    }
}

/// The inverse of [`radius_at`].
#[inline(always)]
fn radial_coordinate(r: f64) -> f64 {
    if r <= 1.0 {
        r
    } else {
        2.0 - 1.0 / r
    }
}

/// First node and the four Lagrange weights of the cubic through nodes i0..i0+3 at `u` (in node
/// units, 0..=n-1); one-sided at the ends.
#[inline(always)]
fn cubic(u: f64, n: usize) -> (usize, [f64; 4]) {
    let i0 = ((u.floor() as isize) - 1).clamp(0, n as isize - 4) as usize;
    let s = u - i0 as f64;
    let (s1, s2, s3) = (s - 1.0, s - 2.0, s - 3.0);
    (
        i0,
        [
            -s1 * s2 * s3 / 6.0,
            0.5 * s * s2 * s3,
            -0.5 * s * s1 * s3,
            s * s1 * s2 / 6.0,
        ],
    )
}

/// One Hertzian contact patch, the physical problem of a direct solve: semi-axes `a` (rolling
/// direction), `b` (m), normal load N, shear modulus G (Pa), friction coefficient mu (f' = f).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Patch {
    pub a: f64,
    pub b: f64,
    pub normal_load: f64,
    pub shear_modulus: f64,
    pub friction: f64,
}

impl Patch {
    /// The reference patch of the table's solves at a/b (any scales give the same normalised
    /// results, see the module doc; a test checks it): c = sqrt(ab) = 5 mm, N = 50 kN,
    /// G = 80 GPa, mu = 0.3.
    pub fn reference(a_over_b: f64) -> Patch {
        let c = 5e-3;
        Patch {
            a: c * a_over_b.sqrt(),
            b: c / a_over_b.sqrt(),
            normal_load: 5e4,
            shear_modulus: 8e10,
            friction: 0.3,
        }
    }

    fn validate(&self) -> Result<(), CreepForceError> {
        for (name, v, unit) in [
            ("a (semi-axis along x)", self.a, "m"),
            ("b (lateral semi-axis)", self.b, "m"),
            ("normal_load", self.normal_load, "N"),
            ("shear_modulus", self.shear_modulus, "Pa"),
            ("friction", self.friction, "-"),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CreepForceError::new(format!(
                    "{name} = {v} {unit}: must be > 0"
                )));
            }
        }
        Ok(())
    }

    /// sqrt(ab) (m).
    fn c(&self) -> f64 {
        (self.a * self.b).sqrt()
    }
}

/// The solver's linear coefficients of one a/b node: [K11, K22, K23, K33, K32].
type Coefficients = [f64; 5];
const NK: usize = 5;
/// What a build job returns: its values, the solves it accepted after a stall, their largest
/// move.
type Solved<T> = (T, usize, f64);

/// A solve that stalls at the iteration limit is accepted when its normalised totals move by
/// less than this over `STALL_SWEEPS` further sweeps (see `RichardsonSolver::solve`).
pub const STALL_ACCEPTED: f64 = 1e-3;
pub const STALL_SWEEPS: usize = 20;
/// Normalised creepage of the solves that give the linear coefficients (extrapolated from it
/// and twice it to zero creepage), and their tolerance: the tangential tolerance is relative
/// to f max p, so small tractions need a tight one.
const LINEAR_PROBE: f64 = 1e-3;
const LINEAR_TOLERANCE: f64 = 1e-11;

/// The two solvers of the Richardson extrapolation for one patch, with their gaps and outputs.
struct RichardsonSolver {
    levels: Vec<(ContactSolver, Vec<f64>, ContactSolution)>,
    h: [f64; 2],
    patch: Patch,
    tolerance: f64,
    /// Solves accepted after a stall, and the largest move of their totals.
    stalled: usize,
    stall_move: f64,
}

impl RichardsonSolver {
    fn new(spec: &TableSpec, patch: Patch) -> Result<Self, CreepForceError> {
        patch.validate()?;
        let e = |m: crate::rolling_contact::ContactError| CreepForceError::new(m.message);
        let (a, b) = (patch.a, patch.b);
        let m = Material::identical(patch.shear_modulus, spec.poisson);
        let settings = Settings {
            tol_normal: spec.tolerance,
            tol_tangential: spec.tolerance,
            displacements: false,
            spin_offset: SPIN_OFFSET,
            ..Settings::default()
        };
        let mut levels = Vec::with_capacity(2);
        for n in [spec.resolution.0, spec.resolution.1] {
            // the inner n x n elements cover the ellipse's bounding box, one free element
            // on each side (as CONTACT's USETAB)
            let grid = Grid::centred(n + 2, n + 2, 2.0 * a / n as f64, 2.0 * b / n as f64);
            let gap = grid.hertz_gap(a, b, &m, patch.normal_load).map_err(e)?;
            let solver = ContactSolver::new(grid, m, settings).map_err(e)?;
            levels.push((solver, gap, ContactSolution::for_grid(&grid)));
        }
        Ok(RichardsonSolver {
            levels,
            h: [
                1.0 / spec.resolution.0 as f64,
                1.0 / spec.resolution.1 as f64,
            ],
            patch,
            tolerance: spec.tolerance,
            stalled: 0,
            stall_move: 0.0,
        })
    }

    /// Normalised (Fx/(mu N), Fy/(mu N), Mz/(mu N c)) at the physical creepages (xi, eta (-),
    /// phi (1/m)), each resolution solved from cold, then extrapolated.
    fn solve(&mut self, creepage: [f64; 3]) -> Result<[f64; 3], String> {
        let p = self.patch;
        let (c_len, mun) = (p.c(), p.friction * p.normal_load);
        let mut res = [[0.0; 3]; 2];
        for (k, (solver, gap, out)) in self.levels.iter_mut().enumerate() {
            // cold start: a node is the same computation whatever was solved before it
            *out = ContactSolution::for_grid(solver.grid());
            let pb = ContactProblem {
                gap,
                normal: NormalCondition::Load(p.normal_load),
                motion: Motion::Steady { creepage },
                friction: Friction::constant(p.friction),
                method: Method::Kalker,
                ellipse: Some((p.a, p.b)),
            };
            solver.solve(&pb, None, out).map_err(|e| e.message)?;
            let totals = |o: &ContactSolution| {
                [
                    o.force[0] / mun,
                    o.force[1] / mun,
                    o.spin_moment / (mun * c_len),
                ]
            };
            if !out.converged {
                // The Gauss-Seidel sweeps can stall in a limit cycle (elements flipping between
                // stick and slip; seen at a/b < 0.2). Accept the solve if the totals move by
                // less than STALL_ACCEPTED over STALL_SWEEPS further sweeps from the stalled
                // state; count it.
                let before = totals(out);
                let limit = solver.settings.max_iter_tangential;
                solver.settings.max_iter_tangential = STALL_SWEEPS;
                let again = solver.solve(&pb, None, out).map_err(|e| e.message);
                solver.settings.max_iter_tangential = limit;
                again?;
                let after = totals(out);
                let moved = (0..3)
                    .map(|i| (after[i] - before[i]).abs())
                    .fold(0.0, f64::max);
                if out.residual_normal > self.tolerance || moved > STALL_ACCEPTED {
                    return Err(format!(
                        "the steady solve at a/b = {:.4}, creepages {creepage:?} (-, -, 1/m) \
                         did not converge (residuals {:.2e}, {:.2e}; totals moved {moved:.1e})",
                        p.a / p.b,
                        out.residual_normal,
                        out.residual_tangential
                    ));
                }
                self.stalled += 1;
                self.stall_move = self.stall_move.max(moved);
            }
            res[k] = totals(out);
        }
        let [h1, h2] = self.h;
        let mut f = [0.0; 3];
        for (i, fi) in f.iter_mut().enumerate() {
            *fi = (h1 * res[1][i] - h2 * res[0][i]) / (h1 - h2);
        }
        Ok(f)
    }

    /// The solver's own linear creep coefficients [K11, K22, K23, K33, K32] of this patch
    /// (Kalker's definitions: `Fx = -G ab K11 xi`; at pure eta `Fy = -G ab K22 eta`,
    /// `Mz = G (ab)^1.5 K32 eta`; at pure spin `Fy = -G (ab)^1.5 K23 phi`, `Mz = -G (ab)^2 K33
    /// phi`; Kalker's reciprocity K32 = K23 holds for the exact theory, the discrete one to its
    /// resolution), from solves at a normalised creepage LINEAR_PROBE and twice it,
    /// extrapolated linearly to zero creepage.
    fn linear_coefficients(&mut self, poisson: f64) -> Result<Coefficients, String> {
        let p = self.patch;
        let (g, c_len, mun) = (p.shear_modulus, p.c(), p.friction * p.normal_load);
        // probe sizes from Kalker's coefficients (only to pick creepages of the right size)
        let ck =
            hertz::kalker_coefficients((p.a / p.b).clamp(KALKER_RANGE.0, KALKER_RANGE.1), poisson)
                .map_err(|e| e.message)?;
        let scale = 3.0 * mun / (g * c_len * c_len);
        let probes = [
            [scale / ck[0], 0.0, 0.0],
            [0.0, scale / ck[1], 0.0],
            [0.0, 0.0, scale / (3.0 * c_len * ck[2] * spin_weight(&ck))],
        ];
        let saved: Vec<f64> = self
            .levels
            .iter()
            .map(|l| l.0.settings.tol_tangential)
            .collect();
        for l in self.levels.iter_mut() {
            l.0.settings.tol_tangential = LINEAR_TOLERANCE;
        }
        let mut k = [0.0; 5];
        let mut run = || -> Result<(), String> {
            for (dir, probe) in probes.iter().enumerate() {
                let mut at = [[0.0; 3]; 2];
                for (m, factor) in [1.0, 2.0].iter().enumerate() {
                    let cr = probe.map(|v| v * LINEAR_PROBE * factor);
                    let f = self.solve(cr)?;
                    // per unit creepage, in Kalker's normalisation
                    let per = cr[dir];
                    at[m] = [
                        -f[0] * mun / (g * c_len * c_len * per),
                        -f[1] * mun / (g * c_len * c_len * per),
                        -f[2] * mun * c_len / (g * c_len.powi(4) * per),
                    ];
                }
                let lin = |i: usize| 2.0 * at[0][i] - at[1][i];
                match dir {
                    0 => k[0] = lin(0),
                    1 => {
                        k[1] = lin(1);
                        k[4] = -lin(2) * c_len;
                    }
                    _ => {
                        k[2] = lin(1) / c_len;
                        k[3] = lin(2);
                    }
                }
            }
            Ok(())
        };
        let r = run();
        for (l, t) in self.levels.iter_mut().zip(saved) {
            l.0.settings.tol_tangential = t;
        }
        r?;
        Ok(k)
    }
}

/// Kalker's exact theory at one patch, computed as a table node is (two cold steady solves at
/// the spec's resolutions, Richardson-extrapolated): the forces on the wheel (Fx, Fy (N), Mz
/// (N m)) at the creepages (xi, eta (-), phi (1/m)).
pub fn exact_forces(
    spec: &TableSpec,
    patch: Patch,
    creepage: [f64; 3],
) -> Result<[f64; 3], CreepForceError> {
    spec.validate()?;
    if !creepage.iter().all(|v| v.is_finite()) {
        return Err(CreepForceError::new(format!(
            "creepages = {creepage:?} (-, -, 1/m): must be finite"
        )));
    }
    let f = RichardsonSolver::new(spec, patch)?
        .solve(creepage)
        .map_err(CreepForceError::new)?;
    let mun = patch.friction * patch.normal_load;
    Ok([mun * f[0], mun * f[1], mun * patch.c() * f[2]])
}

/// The solver's own linear coefficients [K11, K22, K23, K33] at a/b (see the table's
/// normalisation), computed as the table does at its nodes.
pub fn exact_linear_coefficients(
    spec: &TableSpec,
    a_over_b: f64,
) -> Result<Coefficients, CreepForceError> {
    spec.validate()?;
    RichardsonSolver::new(spec, Patch::reference(a_over_b))?
        .linear_coefficients(spec.poisson)
        .map_err(CreepForceError::new)
}

/// Kalker's Hertzian creep-force law, tabulated (module doc). Immutable once built: `Send +
/// Sync`, shared by the patches and threads of a run.
#[derive(Debug, Clone)]
pub struct CreepTable {
    spec: TableSpec,
    /// The linear coefficients K11, K22, K23, K33 of each a/b node, then the nodes (ln a/b,
    /// beta, alpha, t) row-major, 3 values each.
    values: Vec<f64>,
    /// Solves accepted after a stall (`STALL_ACCEPTED`) and their largest residual.
    stalled: usize,
    stall_move: f64,
    source: TableSource,
}

/// 64-bit FNV-1a of the values' bytes (the cache file's checksum).
fn checksum(values: &[f64]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for v in values {
        for byte in v.to_le_bytes() {
            h ^= byte as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

/// The cache directory: `$RAILCORR_CACHE`, else `$XDG_CACHE_HOME/railcorr`, else
/// `$HOME/.cache/railcorr`; None when none is set.
pub fn cache_dir() -> Option<PathBuf> {
    let env = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    env("RAILCORR_CACHE")
        .or_else(|| env("XDG_CACHE_HOME").map(|p| p.join("railcorr")))
        .or_else(|| env("HOME").map(|p| p.join(".cache").join("railcorr")))
}

impl CreepTable {
    /// Builds the table, in parallel (rayon): first the solver's linear coefficients at each
    /// a/b node (the normalisation), then one independent job per (a/b, beta) row of nodes.
    /// Every solve starts cold, so the values do not depend on the number of threads or the
    /// order of the jobs (bitwise).
    pub fn build(spec: &TableSpec) -> Result<CreepTable, CreepForceError> {
        spec.validate()?;
        let start = Instant::now();
        let [na, nt, nz, ne] = spec.nodes;
        let aspects: Vec<f64> = (0..na).map(|ia| aspect_node(ia, na)).collect();
        let coefficients: Vec<Result<Solved<Coefficients>, CreepForceError>> = aspects
            .par_iter()
            .map(|&aob| {
                let mut solver = RichardsonSolver::new(spec, Patch::reference(aob))?;
                let k = solver
                    .linear_coefficients(spec.poisson)
                    .map_err(CreepForceError::new)?;
                if !k.iter().all(|v| v.is_finite() && *v > 0.0) {
                    return Err(CreepForceError::new(format!(
                        "creep-force table: linear coefficients {k:?} at a/b = {aob:.4} are not \
                         all positive"
                    )));
                }
                Ok((k, solver.stalled, solver.stall_move))
            })
            .collect();
        let mut values = Vec::with_capacity(spec.len());
        let (mut stalled, mut stall_move) = (0, 0.0f64);
        for r in coefficients {
            let (k, n, m) = r?;
            values.extend_from_slice(&k);
            stalled += n;
            stall_move = stall_move.max(m);
        }
        let norm: Vec<Coefficients> = values
            .chunks_exact(NK)
            .map(|c| [c[0], c[1], c[2], c[3], c[4]])
            .collect();
        let jobs: Vec<(usize, usize)> = (0..na)
            .flat_map(|ia| (0..ne).map(move |ie| (ia, ie)))
            .collect();
        let rows: Vec<Result<Solved<Vec<f64>>, CreepForceError>> = jobs
            .par_iter()
            .map(|&(ia, ie)| {
                let patch = Patch::reference(aspects[ia]);
                let to_creepage = Normalisation::new(&norm[ia], &patch);
                let beta = -FRAC_PI_2 + std::f64::consts::PI * ie as f64 / (ne - 1) as f64;
                // exact zeros at the poles (pure spin): every azimuth is the same point
                let pole = ie == 0 || ie == ne - 1;
                let (cb, sb) = if pole {
                    (0.0, if ie == 0 { -1.0 } else { 1.0 })
                } else {
                    (beta.cos(), beta.sin())
                };
                let mut solver = RichardsonSolver::new(spec, patch)?;
                let mut row = vec![0.0; nz * nt * 3];
                for iz in 0..nz {
                    if pole && iz > 0 {
                        let (first, rest) = row.split_at_mut(iz * nt * 3);
                        rest[..nt * 3].copy_from_slice(&first[..nt * 3]);
                        continue;
                    }
                    let alpha = FRAC_PI_2 * iz as f64 / (nz - 1) as f64;
                    let (ca, sa) = match iz {
                        0 => (1.0, 0.0),
                        _ if iz == nz - 1 => (0.0, 1.0),
                        _ => (alpha.cos(), alpha.sin()),
                    };
                    let d = [cb * ca, cb * sa, sb];
                    row[iz * nt * 3..iz * nt * 3 + 3].copy_from_slice(&linear(&norm[ia], d));
                    for it in 1..nt {
                        let r = radius_at(2.0 * it as f64 / (nt - 1) as f64);
                        let v = d.map(|x| r * x);
                        let f = solver
                            .solve(to_creepage.physical(v))
                            .map_err(CreepForceError::new)?;
                        let g = f.map(|x| x * (1.0 + 1.0 / r));
                        row[(iz * nt + it) * 3..(iz * nt + it) * 3 + 3].copy_from_slice(&g);
                    }
                }
                Ok((row, solver.stalled, solver.stall_move))
            })
            .collect();
        for r in rows {
            let (row, k, w) = r?;
            values.extend_from_slice(&row);
            stalled += k;
            stall_move = stall_move.max(w);
        }
        Ok(CreepTable {
            spec: *spec,
            values,
            stalled,
            stall_move,
            source: TableSource::Built {
                seconds: start.elapsed().as_secs_f64(),
                cache: "not cached".into(),
            },
        })
    }

    /// The standard table ([`TableSpec::standard`]) for Poisson's ratio `poisson`, from the
    /// cache directory ([`cache_dir`]) or built and cached there.
    pub fn cached(poisson: f64) -> Result<CreepTable, CreepForceError> {
        Self::cached_in(&TableSpec::standard(poisson), cache_dir().as_deref())
    }

    /// The table of `spec` from `dir` (read if valid, else built and written there atomically);
    /// `dir = None` builds without caching. A cache that cannot be written is not an error:
    /// the table is still returned, and its source says why it was not cached.
    pub fn cached_in(spec: &TableSpec, dir: Option<&Path>) -> Result<CreepTable, CreepForceError> {
        spec.validate()?;
        let Some(dir) = dir else {
            let mut t = Self::build(spec)?;
            if let TableSource::Built { cache, .. } = &mut t.source {
                *cache = "not cached: no cache directory ($RAILCORR_CACHE, $HOME unset)".into();
            }
            return Ok(t);
        };
        let path = dir.join(spec.file_name());
        if let Some(t) = Self::read(spec, &path) {
            return Ok(t);
        }
        let mut t = Self::build(spec)?;
        let note = match t.write(dir, &path) {
            Ok(()) => format!("cached at {}", path.display()),
            Err(e) => format!("not cached: {e}"),
        };
        if let TableSource::Built { cache, .. } = &mut t.source {
            *cache = note;
        }
        Ok(t)
    }

    /// Reads a cache file; None if it is missing, foreign, truncated or corrupt.
    pub fn read(spec: &TableSpec, path: &Path) -> Option<CreepTable> {
        let bytes = std::fs::read(path).ok()?;
        let marker = b"\nend\n";
        let end = bytes.windows(marker.len()).position(|w| w == marker)? + marker.len();
        let header = std::str::from_utf8(&bytes[..end]).ok()?;
        let mut identity = String::new();
        let (mut sum, mut build_seconds, mut stalls) = (None, None, None);
        for line in header.lines() {
            if let Some(v) = line.strip_prefix("checksum = fnv1a64 ") {
                sum = u64::from_str_radix(v.trim_start_matches("0x"), 16).ok();
            } else if let Some(v) = line.strip_prefix("build_seconds = ") {
                build_seconds = v.parse::<f64>().ok();
            } else if let Some(v) = line.strip_prefix("stalled = ") {
                let mut it = v.split(" max_move ");
                stalls = match (it.next(), it.next()) {
                    (Some(k), Some(r)) => k.parse::<usize>().ok().zip(r.parse::<f64>().ok()),
                    _ => None,
                };
            } else if line != "end" {
                identity.push_str(line);
                identity.push('\n');
            }
        }
        if identity != spec.identity() {
            return None;
        }
        let data = &bytes[end..];
        if data.len() != 8 * spec.len() {
            return None;
        }
        let values: Vec<f64> = data
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect();
        if sum? != checksum(&values) || values.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let (stalled, stall_move) = stalls?;
        Some(CreepTable {
            spec: *spec,
            values,
            stalled,
            stall_move,
            source: TableSource::Loaded {
                path: path.to_path_buf(),
                build_seconds: build_seconds?,
            },
        })
    }

    /// Writes the table to `path` in `dir`: a temporary file in the same directory, then a
    /// rename (atomic on POSIX), so a reader never sees a partial file.
    fn write(&self, dir: &Path, path: &Path) -> std::io::Result<()> {
        use std::io::Write;
        std::fs::create_dir_all(dir)?;
        let seconds = match self.source {
            TableSource::Built { seconds, .. } => seconds,
            TableSource::Loaded { build_seconds, .. } => build_seconds,
        };
        let mut bytes = self.spec.identity().into_bytes();
        bytes.extend_from_slice(
            format!(
                "checksum = fnv1a64 0x{:016x}\nbuild_seconds = {seconds}\nstalled = {} \
                 max_move {:e}\nend\n",
                checksum(&self.values),
                self.stalled,
                self.stall_move
            )
            .as_bytes(),
        );
        for v in &self.values {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        let tmp = dir.join(format!(
            ".{}.tmp{}-{}",
            self.spec.file_name(),
            std::process::id(),
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_nanos())
                .unwrap_or(0)
        ));
        let result = (|| {
            let mut f = std::fs::File::create(&tmp)?;
            f.write_all(&bytes)?;
            f.sync_all()?;
            std::fs::rename(&tmp, path)
        })();
        if result.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        result
    }

    pub fn spec(&self) -> &TableSpec {
        &self.spec
    }
    pub fn source(&self) -> &TableSource {
        &self.source
    }
    /// The stored values (3 per node, module doc's order).
    pub fn values(&self) -> &[f64] {
        &self.values
    }
    /// Solves accepted after a stall at the iteration limit, and the largest move of their
    /// normalised totals over `STALL_SWEEPS` further sweeps (`STALL_ACCEPTED` at most).
    pub fn stalls(&self) -> (usize, f64) {
        (self.stalled, self.stall_move)
    }

    /// One line: what the table is and where it came from.
    pub fn describe(&self) -> String {
        let s = &self.spec;
        let [na, nt, nz, ne] = s.nodes;
        let what = format!(
            "Kalker's exact theory tabulated, nu = {}, Richardson {}/{} elements, \
             {na} x {nt} x {nz} x {ne} nodes, {} solves stalled (totals steady to {:.1e})",
            s.poisson, s.resolution.0, s.resolution.1, self.stalled, self.stall_move
        );
        match &self.source {
            TableSource::Built { seconds, cache } => {
                format!("{what}; built in {seconds:.1} s, {cache}")
            }
            TableSource::Loaded {
                path,
                build_seconds,
            } => format!(
                "{what}; loaded from {} (built in {build_seconds:.1} s)",
                path.display()
            ),
        }
    }

    /// The table's linear coefficients [K11, K22, K23, K33, K32] at a/b (the solver's, at the a/b
    /// nodes, interpolated as the table is): the normalisation of the creepages, and the
    /// table's small-creepage limit.
    pub fn coefficients(&self, a_over_b: f64) -> Coefficients {
        let (ia, wa) = self.aspect_weights(a_over_b);
        self.coefficients_at(ia, &wa)
    }

    #[inline(always)]
    fn aspect_weights(&self, a_over_b: f64) -> (usize, [f64; 4]) {
        let na = self.spec.nodes[0];
        let (la0, la1) = (ASPECT_RANGE.0.ln(), ASPECT_RANGE.1.ln());
        let la = a_over_b.ln().clamp(la0, la1);
        cubic((la - la0) / (la1 - la0) * (na - 1) as f64, na)
    }

    #[inline(always)]
    fn coefficients_at(&self, ia: usize, wa: &[f64; 4]) -> Coefficients {
        let mut k = [0.0; NK];
        for (d, w) in wa.iter().enumerate() {
            let c = &self.values[NK * (ia + d)..NK * (ia + d) + NK];
            for (ki, ci) in k.iter_mut().zip(c) {
                *ki += w * ci;
            }
        }
        k
    }

    /// Interpolated normalised results (Fx/(mu N), Fy/(mu N), Mz/(mu N c)) at a/b (its node
    /// weights) and the table's coordinates `v` (module doc). No allocation.
    #[inline]
    fn lookup(&self, ia: usize, wa: &[f64; 4], v: [f64; 3]) -> [f64; 3] {
        let [mut x, mut y, mut s] = v;
        // fold onto xi' >= 0, eta' >= 0 by the symmetries (module doc); -0 folds like 0, so
        // that the lookup is exactly odd in the creepages
        let sign_x = if x.is_sign_negative() {
            x = -x;
            -1.0
        } else {
            1.0
        };
        let sign_y = if y.is_sign_negative() {
            y = -y;
            s = -s;
            -1.0
        } else {
            1.0
        };
        let rho = (x * x + y * y).sqrt();
        let r = (rho * rho + s * s).sqrt();
        if r == 0.0 {
            return [0.0; 3];
        }
        let [na, nt, nz, ne] = self.spec.nodes;
        let t = radial_coordinate(r);
        let alpha = y.atan2(x);
        let beta = s.atan2(rho);
        let (ie, we) = cubic(
            (beta + FRAC_PI_2) / std::f64::consts::PI * (ne - 1) as f64,
            ne,
        );
        let (iz, wz) = cubic(alpha / FRAC_PI_2 * (nz - 1) as f64, nz);
        let (it, wt) = cubic(0.5 * t * (nt - 1) as f64, nt);
        let v = &self.values[NK * na..];
        // one partial sum per a/b node: four independent chains of additions
        let mut part = [[0.0; 3]; 4];
        for (da, wa) in wa.iter().enumerate() {
            let acc = &mut part[da];
            for (de, we) in we.iter().enumerate() {
                let wae = wa * we;
                for (dz, wz) in wz.iter().enumerate() {
                    let w3 = wae * wz;
                    let base = ((((ia + da) * ne + ie + de) * nz + iz + dz) * nt + it) * 3;
                    let node = &v[base..base + 12];
                    let mut g = [0.0; 3];
                    for (dt, wt) in wt.iter().enumerate() {
                        g[0] += wt * node[3 * dt];
                        g[1] += wt * node[3 * dt + 1];
                        g[2] += wt * node[3 * dt + 2];
                    }
                    acc[0] += w3 * g[0];
                    acc[1] += w3 * g[1];
                    acc[2] += w3 * g[2];
                }
            }
        }
        let f = [0, 1, 2].map(|k| (part[0][k] + part[1][k]) + (part[2][k] + part[3][k]));
        // back from G = F (1 + 1/|v|); the cubic can overshoot the Coulomb bound near full
        // slip by ~1 %: |(Fx, Fy)| is capped at mu N
        let back = r / (1.0 + r);
        let (fx, fy, mz) = (f[0] * back, f[1] * back, f[2] * back);
        let cap = fx.hypot(fy).max(1.0);
        [sign_x * fx / cap, sign_y * fy / cap, sign_y * mz / cap]
    }
}

impl CreepForceLaw for CreepTable {
    /// Tangential forces on the wheel. The table normalises with its own coefficients; the
    /// patch's Kalker coefficients only give the linear forces of `saturation` =
    /// |(fx, fy)| / |(Fx', Fy')|. No allocation.
    #[inline]
    fn forces(&self, p: &CreepPatch) -> CreepForces {
        let normal_load = p.normal_load;
        if normal_load <= 0.0 {
            return CreepForces::UNLOADED;
        }
        let [xi, eta, phi] = p.creepage;
        let [a, b] = p.semi_axes;
        let (shear_modulus, friction) = (p.shear_modulus, p.friction);
        let (ia, wa) = self.aspect_weights(a / b);
        let k = self.coefficients_at(ia, &wa);
        let patch = Patch {
            a,
            b,
            normal_load,
            shear_modulus,
            friction,
        };
        let v = Normalisation::new(&k, &patch).table([xi, eta, phi]);
        let f = self.lookup(ia, &wa, v);
        let mun = friction * normal_load;
        let (fx, fy) = (mun * f[0], mun * f[1]);
        let lin = kalker_linear(p);
        CreepForces {
            fx,
            fy,
            mz: mun * patch.c() * f[2],
            saturation: saturation_ratio(fx, fy, lin),
        }
    }
}

/// The map between physical creepages (xi, eta, phi) and the table's coordinates
/// `v = (xi', eta', w psi'/3)` for one patch, with the table's coefficients K:
/// `xi' = G c^2 K11 xi / (3 mu N)`, `eta' = G c^2 K22 eta / (3 mu N)`,
/// `psi' = G c^3 K23 phi / (mu N)` (USETAB's form), `w = sqrt(1 + (K33/K23)^2)`.
struct Normalisation {
    scale: [f64; 3],
}

impl Normalisation {
    #[inline(always)]
    fn new(k: &[f64], p: &Patch) -> Normalisation {
        let c = p.c();
        let s = p.shear_modulus * c * c / (3.0 * p.friction * p.normal_load);
        Normalisation {
            scale: [s * k[0], s * k[1], s * c * k[2] * spin_weight(k)],
        }
    }
    #[inline(always)]
    fn table(&self, creepage: [f64; 3]) -> [f64; 3] {
        [
            self.scale[0] * creepage[0],
            self.scale[1] * creepage[1],
            self.scale[2] * creepage[2],
        ]
    }
    fn physical(&self, v: [f64; 3]) -> [f64; 3] {
        [
            v[0] / self.scale[0],
            v[1] / self.scale[1],
            v[2] / self.scale[2],
        ]
    }
}

/// The linear theory of the coefficients `k` in the table's coordinates, per unit |v| in the
/// direction `d` (unit vector of v = (xi', eta', w psi'/3)): `Fx/(mu N) = -3 xi'`,
/// `Fy/(mu N) = -3 eta' - psi'`, `Mz/(mu N c) = 3 (K32/K22) eta' - (K33/K23) psi'`: the
/// table's t = 0 node of G = F (1 + 1/|v|).
fn linear(k: &Coefficients, d: [f64; 3]) -> [f64; 3] {
    let psi = 3.0 * d[2] / spin_weight(k);
    [
        -3.0 * d[0],
        -3.0 * d[1] - psi,
        3.0 * k[4] / k[1] * d[1] - k[3] / k[2] * psi,
    ]
}

/// a/b of node `ia` of `na` (uniform in ln a/b over ASPECT_RANGE).
fn aspect_node(ia: usize, na: usize) -> f64 {
    let (la0, la1) = (ASPECT_RANGE.0.ln(), ASPECT_RANGE.1.ln());
    (la0 + (la1 - la0) * ia as f64 / (na - 1) as f64).exp()
}

#[cfg(test)]
mod tests;
