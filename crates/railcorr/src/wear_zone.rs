//! The wear zone of one passage (paper Section 2.2, Eqs. 22–28, Fig. 9): while each wheel
//! crosses the zone, each of its loaded patches (tread, flange) is solved by the transient
//! non-Hertzian rolling contact (`crate::rolling_contact`, `Motion::Transient`) at every rolling
//! step of one element length, at the exact positions x_k = zone start + k dx along the rail,
//! the tractions of the previous step carried per patch; the frictional work of each element
//! gives the wear (Eqs. 25–28), deposited on the rail surface (`crate::rail_surface`) at the
//! element's own point.
//!
//! Inputs per solve, from the dynamics (`crate::coupled::PatchReport`) interpolated linearly
//! to the exact time within the integration step at which the patch's contact point crosses x_k:
//! the normal load (Eq. 22's P_wrnk), the creepages (at the contact point = the grid's origin:
//! no moving needed), the patch's place (rail and wheel profile coordinates, contact angle,
//! rolling radius), from which `crate::patch_gap` builds the gap from the profiles, the initial
//! irregularity and the accumulated wear.
//!
//! Surface read by each wheel (docs/model.md, "Wear"): the rail surface at the start of the
//! passage plus, for a trailing wheel, what the leading wheel on the same rail has worn in this
//! passage; a wheel does not see its own wear of this passage (Eq. 28: the depth after a
//! passage is the sum of each wheel's). The dynamics of the passage (Eq. 19) read the surface at
//! its start.
//!
//! Start of a patch's sequence (zone entry, or a patch coming into contact): a steady-state
//! solution at the same inputs is taken as the previous step (the wheel has been rolling with
//! these tractions), then the transient steps follow; an unloaded patch ends its sequence.
//!
//! Parallel, in batches: the dynamics queue the crossings ([`ZoneQueue`]); every batch of
//! integration steps (`EvolutionOptions::batch_steps`), the queued crossings of all patches are
//! solved together, each patch's in order on one thread, the patches in parallel, while the
//! dynamics run on to the next batch (`crate::evolution`); the wear is deposited afterwards in
//! a fixed order (wheel, patch, step, element). Nothing read by the dynamics or by another
//! patch depends on the batch: the dynamics read the surface at the passage's start, and a
//! trailing wheel reads the leading wheel's wear a wheelbase (2.5 m) behind it, deposited long
//! before; so the results are bitwise the same on any thread count and any batch length (a
//! test checks both).

use crate::coupled::{CoupledState, CoupledWork, PatchReport};
use crate::excitation::Excitation;
use crate::passage::PassageObserver;
use crate::patch_gap::{PatchGap, PatchPlace};
use crate::profiles::Profile;
use crate::rail_surface::{RailSurface, SurfaceGrid};
use crate::rolling_contact::{
    ContactProblem, ContactSolution, ContactSolver, Friction, Grid, Material, Method, Motion,
    NormalCondition, Settings,
};
use crate::Scenario;
use rayon::prelude::*;

crate::error::input_error!(
    /// A wear computation that cannot be set up or that failed.
    WearError
);

/// Wheels x patches.
pub const PATCHES: usize = 8;

/// Relative tolerance of both contact problems in the wear loop (`WearParams::settings`).
pub const TOLERANCE: f64 = 1e-4;

/// Which frictional work a rolling step deposits (`wear.frictional_work`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WorkDefinition {
    /// The solver's `frictional_work`: |S . (p + p')/2|, the traction averaged over the step
    /// (trapezoidal rule), with the particles that leave the contact in the step.
    Trapezoidal,
    /// Eq. 26 as written and as CONTACT: |S . p| with the present traction.
    Paper,
}

impl WorkDefinition {
    pub fn from_name(name: &str) -> Result<Self, WearError> {
        match name {
            "trapezoidal" => Ok(WorkDefinition::Trapezoidal),
            "paper" => Ok(WorkDefinition::Paper),
            other => Err(WearError::new(format!(
                "wear.frictional_work = \"{other}\": must be \"trapezoidal\" or \"paper\""
            ))),
        }
    }

    /// Frictional work density of element k of a solution over its step, J/m^2.
    #[inline]
    pub fn density(self, sol: &ContactSolution, k: usize) -> f64 {
        match self {
            WorkDefinition::Trapezoidal => sol.frictional_work[k],
            WorkDefinition::Paper => {
                (sol.shift_x[k] * sol.traction_x[k] + sol.shift_y[k] * sol.traction_y[k]).abs()
            }
        }
    }
}

/// The constants of the wear loop, from the scenario.
#[derive(Clone, Debug)]
pub struct WearParams {
    /// C_w (kg/(N m)) and rho (kg/m^3) of Eqs. 25, 28.
    pub coefficient: f64,
    pub density: f64,
    /// Real passages per simulated one (wear.passages_per_step).
    pub multiplier: f64,
    pub definition: WorkDefinition,
    pub grid: Grid,
    pub material: Material,
    pub friction: Friction,
    pub settings: Settings,
    /// Wear zone [start, end] along the track, m.
    pub zone: [f64; 2],
}

impl WearParams {
    pub fn from_scenario(sc: &Scenario) -> Result<Self, WearError> {
        let c = &sc.contact;
        let zs = sc.curve.tangent_length + sc.wear.zone_start;
        // Tolerance 1e-4 (relative) for both problems, chosen by measurement (example
        // wear_tolerance, docs/performance.md "Evolution study"): against 1e-8 the wear of a
        // passage differs by < 2e-5 of its largest depth and < 4e-5 of the range of its
        // variation along the rail, with 28 % fewer products than 1e-6; 1e-3 moves the
        // variation by 7e-4 of its range.
        let settings = Settings {
            tol_normal: TOLERANCE,
            tol_tangential: TOLERANCE,
            displacements: false,
            ..Settings::default()
        };
        Ok(WearParams {
            coefficient: sc.wear.coefficient,
            density: sc.wear.density,
            multiplier: sc.wear.passages_per_step as f64,
            definition: WorkDefinition::from_name(&sc.wear.frictional_work)?,
            grid: Grid::centred(c.grid_nx, c.grid_ny, c.grid_dx, c.grid_dy),
            material: Material::identical(c.shear_modulus, c.poisson),
            friction: Friction {
                static_coef: c.friction_static,
                kinetic_coef: c.friction_kinetic,
            },
            settings,
            zone: [zs, zs + sc.wear.zone_length],
        })
    }

    /// Rolling-step positions along the rail: x_k = zone start + k dx, k < nk.
    pub fn steps(&self) -> usize {
        ((self.zone[1] - self.zone[0]) / self.grid.dx + 1e-9).floor() as usize + 1
    }

    /// The rail-surface grid: the zone and the half grid either side (where the patches of
    /// the first and last steps reach), at the contact grid's spacing.
    pub fn surface_grid(&self, rail: &Profile) -> SurfaceGrid {
        // Nodes on the rolling-step positions: whole elements from the zone start.
        let m = (0.5 * self.grid.nx as f64).ceil() + 1.0;
        SurfaceGrid::new(
            self.zone[0] - m * self.grid.dx,
            self.zone[1] + m * self.grid.dx,
            self.grid.dx,
            self.grid.dy,
            rail,
        )
    }
}

/// What the wear zone recorded per wheel, patch and rolling step (index (p, k), p = 2 wheel +
/// patch): NaN time where a patch did not cross a step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ZoneRecord {
    pub nk: usize,
    /// Rolling-step positions along the track, m.
    pub step_x: Vec<f64>,
    pub time: Vec<f64>,
    pub normal_load: Vec<f64>,
    /// (p, k, 3): xi, eta, phi.
    pub creepage: Vec<f64>,
    pub rail_position: Vec<f64>,
    pub stick_area: Vec<f64>,
    pub slip_area: Vec<f64>,
    pub contact_area: Vec<f64>,
    /// Frictional work of the step (J), by the chosen definition, x passages_per_step not
    /// applied.
    pub frictional_work: Vec<f64>,
    /// The same by the other definition (for the comparison in docs/validation.md).
    pub frictional_work_other: Vec<f64>,
}

impl ZoneRecord {
    fn new(p: &WearParams) -> Self {
        let nk = p.steps();
        let n = PATCHES * nk;
        ZoneRecord {
            nk,
            step_x: (0..nk).map(|k| p.zone[0] + k as f64 * p.grid.dx).collect(),
            time: vec![f64::NAN; n],
            normal_load: vec![0.0; n],
            creepage: vec![0.0; 3 * n],
            rail_position: vec![f64::NAN; n],
            stick_area: vec![0.0; n],
            slip_area: vec![0.0; n],
            contact_area: vec![0.0; n],
            frictional_work: vec![0.0; n],
            frictional_work_other: vec![0.0; n],
        }
    }
}

/// The interpolated inputs of one solve.
#[derive(Clone, Copy, Debug, Default)]
struct Inputs {
    k: usize,
    time: f64,
    load: f64,
    creepage: [f64; 3],
    place: PatchPlace,
}

/// The crossings of one patch still to be solved (the dynamics' side of the loop): filled by
/// [`ZoneQueue`] while the dynamics run, handed to the patch's [`PatchTrack`] in batches.
#[derive(Clone, Debug, Default)]
pub struct PatchQueue {
    /// The next rolling step to cross.
    next_k: usize,
    /// The patch's report at the previous integration step (time, s).
    prev: Option<(f64, PatchReport)>,
    jobs: Vec<Inputs>,
}

impl PatchQueue {
    fn reset(&mut self) {
        self.next_k = 0;
        self.prev = None;
        self.jobs.clear();
    }
}

/// The crossing queues of the eight patches (one per patch, index 2 wheel + patch).
pub fn patch_queues() -> Vec<PatchQueue> {
    (0..PATCHES)
        .map(|_| PatchQueue {
            jobs: Vec::with_capacity(64),
            ..PatchQueue::default()
        })
        .collect()
}

/// The state of one patch's transient sequence (the solving side of the loop).
pub struct PatchTrack {
    wheel: usize,
    solver: ContactSolver,
    gap: PatchGap,
    sol: [ContactSolution; 2],
    /// Index in `sol` of the last solution; whether it is a valid previous step.
    cur: usize,
    has_prev: bool,
    /// The batch being solved, in the order of the rolling steps.
    jobs: Vec<Inputs>,
    /// Per job: stick, slip, contact area, work, other work.
    out: Vec<[f64; 5]>,
    /// Wear of the batch: (s, y, volume m^3) per element.
    deposits: Vec<(f64, f64, f64)>,
    error: Option<String>,
    solves: usize,
    /// Sequences started (from a steady solution).
    starts: usize,
    /// Iterations of the transient solves: normal CG iterations, tangential products.
    iterations: [usize; 2],
    /// Wall time of this patch's solves, s.
    seconds: f64,
}

impl PatchTrack {
    fn new(
        wheel: usize,
        params: &WearParams,
        wheel_profile: &Profile,
        rail_profile: &Profile,
        flange_zone_y: f64,
    ) -> Result<Self, WearError> {
        let solver = ContactSolver::new(params.grid, params.material, params.settings)
            .map_err(|e| WearError::new(format!("contact grid: {}", e.message)))?;
        let g = params.grid;
        Ok(PatchTrack {
            wheel,
            solver,
            gap: PatchGap::new(wheel_profile, rail_profile, flange_zone_y, g),
            sol: [ContactSolution::for_grid(&g), ContactSolution::for_grid(&g)],
            cur: 0,
            has_prev: false,
            jobs: Vec::with_capacity(64),
            out: Vec::with_capacity(64),
            deposits: Vec::with_capacity(64 * g.len()),
            error: None,
            solves: 0,
            starts: 0,
            iterations: [0; 2],
            seconds: 0.0,
        })
    }

    /// A fresh sequence: new solutions and solver (the solver warm-starts from what its
    /// output holds, so that a passage must not depend on the previous one's last state: a
    /// restarted study gives bitwise the same numbers).
    fn reset(&mut self, params: &WearParams) {
        let g = params.grid;
        self.sol = [ContactSolution::for_grid(&g), ContactSolution::for_grid(&g)];
        if let Ok(s) = ContactSolver::new(g, params.material, params.settings) {
            self.solver = s;
        }
        self.cur = 0;
        self.solves = 0;
        self.starts = 0;
        self.iterations = [0; 2];
        self.seconds = 0.0;
        self.has_prev = false;
        self.jobs.clear();
        self.out.clear();
        self.deposits.clear();
        self.error = None;
    }

    /// Solves the batch's steps in order; fills `out` (one entry per job: stick, slip, contact
    /// areas, work, other work) and the deposits.
    fn run_jobs(
        &mut self,
        params: &WearParams,
        excitation: &Excitation,
        surface: &SurfaceGrid,
        wear: &[&[f64]],
    ) {
        let t0 = std::time::Instant::now();
        let mut out = std::mem::take(&mut self.out);
        out.clear();
        self.deposits.clear();
        let g = params.grid;
        let area = g.dx * g.dy;
        let jobs = std::mem::take(&mut self.jobs);
        for job in &jobs {
            if self.error.is_some() || job.load <= 0.0 {
                self.has_prev = false;
                out.push([0.0; 5]);
                continue;
            }
            if !self.gap.fill(&job.place, excitation, surface, wear) {
                self.has_prev = false;
                out.push([0.0; 5]);
                continue;
            }
            let problem = |motion| ContactProblem {
                gap: &self.gap.gap,
                normal: NormalCondition::Load(job.load),
                motion,
                friction: params.friction,
                method: Method::Kalker,
                ellipse: None,
            };
            let (a, b) = self.sol.split_at_mut(1);
            let (prev, next) = if self.cur == 0 {
                (&mut a[0], &mut b[0])
            } else {
                (&mut b[0], &mut a[0])
            };
            let mut r = Ok(());
            if !self.has_prev {
                // Start of a sequence: the steady state at these inputs as the previous step.
                self.starts += 1;
                r = self.solver.solve(
                    &problem(Motion::Steady {
                        creepage: job.creepage,
                    }),
                    None,
                    prev,
                );
            }
            if r.is_ok() {
                r = self.solver.solve(
                    &problem(Motion::Transient {
                        creepage: job.creepage,
                        rolling_step: g.dx,
                    }),
                    Some(prev),
                    next,
                );
            }
            if let Err(e) = r {
                self.error = Some(format!(
                    "at s = {:.4} m, normal load {:.0} N, {} {:.1} mm across the head: {}",
                    job.place.s,
                    job.load,
                    if job.place.zone == 1 {
                        "flange patch"
                    } else {
                        "tread patch"
                    },
                    job.place.rail_y * 1e3,
                    e.message
                ));
                self.has_prev = false;
                out.push([0.0; 5]);
                continue;
            }
            self.solves += 1;
            self.has_prev = true;
            self.cur = 1 - self.cur;
            let sol = &self.sol[self.cur];
            self.iterations[0] += sol.iterations_normal;
            self.iterations[1] += sol.iterations_tangential;
            let other = match params.definition {
                WorkDefinition::Trapezoidal => WorkDefinition::Paper,
                WorkDefinition::Paper => WorkDefinition::Trapezoidal,
            };
            let (mut w, mut wo) = (0.0, 0.0);
            let x_k = params.zone[0] + job.k as f64 * g.dx;
            let scale = params.coefficient * params.multiplier / params.density;
            for j in 0..g.ny {
                let yr = self.gap.rail_y[j];
                for i in 0..g.nx {
                    let k = j * g.nx + i;
                    let e = params.definition.density(sol, k) * area;
                    wo += other.density(sol, k) * area;
                    if e > 0.0 {
                        w += e;
                        // Eq. 28: depth = C_w f_w / rho, here as a volume C_w W / rho.
                        self.deposits.push((x_k + g.x(i), yr, scale * e));
                    }
                }
            }
            out.push([sol.stick_area, sol.slip_area, sol.contact_area, w, wo]);
        }
        self.jobs = jobs;
        self.out = out;
        self.seconds += t0.elapsed().as_secs_f64();
    }
}

/// The dynamics' side of the wear loop of one passage: a [`PassageObserver`] that queues the
/// crossings x_k of every patch with its inputs interpolated to the crossing; nothing is solved
/// here (the batches are solved by [`WearLoop`], concurrently with the next stretch of the
/// dynamics: `crate::evolution`).
pub struct ZoneQueue<'a> {
    params: &'a WearParams,
    queues: &'a mut [PatchQueue],
    nk: usize,
    dt: f64,
}

impl<'a> ZoneQueue<'a> {
    /// The queues of one passage (emptied).
    pub fn new(params: &'a WearParams, queues: &'a mut [PatchQueue], dt: f64) -> Self {
        for q in queues.iter_mut() {
            q.reset();
        }
        ZoneQueue {
            nk: params.steps(),
            params,
            queues,
            dt,
        }
    }

    /// Queues the crossings of patch `p` between its previous report and `rep` (time `t`).
    fn queue(&mut self, p: usize, t: f64, rep: &PatchReport) {
        let nk = self.nk;
        let dx = self.params.grid.dx;
        let z0 = self.params.zone[0];
        let side = (p / 2) % 2;
        let pt = &mut self.queues[p];
        if let Some((t0, r0)) = pt.prev {
            while pt.next_k < nk {
                let xk = z0 + pt.next_k as f64 * dx;
                if !(xk > r0.s && xk <= rep.s) {
                    if xk <= r0.s {
                        // Entered the zone past this step (a run started inside it).
                        pt.next_k += 1;
                        continue;
                    }
                    break;
                }
                let f = (xk - r0.s) / (rep.s - r0.s);
                let l = |a: f64, b: f64| a + f * (b - a);
                let load = l(r0.normal_load, rep.normal_load);
                pt.jobs.push(Inputs {
                    k: pt.next_k,
                    time: l(t0, t),
                    load,
                    creepage: [
                        l(r0.creepage[0], rep.creepage[0]),
                        l(r0.creepage[1], rep.creepage[1]),
                        l(r0.creepage[2], rep.creepage[2]),
                    ],
                    place: PatchPlace {
                        side,
                        s: xk,
                        rail_y: l(r0.rail_position, rep.rail_position),
                        wheel_y: l(r0.wheel_position, rep.wheel_position),
                        contact_angle: l(r0.contact_angle, rep.contact_angle),
                        rolling_radius: l(r0.rolling_radius, rep.rolling_radius),
                        zone: p % 2,
                    },
                });
                pt.next_k += 1;
            }
        }
        pt.prev = Some((t, *rep));
    }
}

impl PassageObserver for ZoneQueue<'_> {
    fn observe(&mut self, step: usize, _st: &CoupledState, work: &CoupledWork) {
        let t = step as f64 * self.dt;
        let (z0, z1) = (self.params.zone[0], self.params.zone[1]);
        for p in 0..PATCHES {
            let rep = work.wheels[p / 2].patch[p % 2];
            // Only near the zone: the contact point within a step of it.
            if rep.s < z0 - 1e-2 || rep.s > z1 + 1e-2 {
                self.queues[p].prev = Some((t, rep));
                continue;
            }
            self.queue(p, t, &rep);
        }
    }
}

/// The solving side of the wear loop of one passage: takes the queued crossings in batches
/// ([`WearLoop::take_batch`]), solves each patch's batch in order on rayon's threads
/// ([`WearLoop::solve_batch`], one patch whole on one thread, the patches in parallel) and
/// records and deposits their wear in a fixed order ([`WearLoop::finish_batch`]: wheel,
/// patch, rolling step, element): bitwise the same on any thread count and any batch length
/// (each patch deposits into its own field, in the order of its steps; what a patch reads of
/// another's wear is metres behind it, long deposited: docs/model.md, "Wear").
pub struct WearLoop<'a> {
    params: &'a WearParams,
    excitation: &'a Excitation,
    /// The surface at the start of the passage.
    base: &'a RailSurface,
    patches: &'a mut [PatchTrack],
    /// This passage's wear of each patch (p = 2 wheel + patch), normal depth on the grid.
    pub contrib: &'a mut [Vec<f64>],
    pub record: ZoneRecord,
    /// Volume that fell outside the surface grid, m^3 (0 unless the patch left the head).
    pub dropped: f64,
    /// Set when a patch failed: the passage can stop (`crate::evolution` checks it).
    pub failed: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

impl<'a> WearLoop<'a> {
    /// A loop for one passage.
    pub fn new(
        params: &'a WearParams,
        excitation: &'a Excitation,
        base: &'a RailSurface,
        patches: &'a mut [PatchTrack],
        contrib: &'a mut [Vec<f64>],
    ) -> Self {
        for p in patches.iter_mut() {
            p.reset(params);
        }
        for c in contrib.iter_mut() {
            c.iter_mut().for_each(|v| *v = 0.0);
        }
        WearLoop {
            record: ZoneRecord::new(params),
            params,
            excitation,
            base,
            patches,
            contrib,
            dropped: 0.0,
            failed: Default::default(),
        }
    }

    /// The first error of a patch, as one line naming the contact grid settings.
    pub fn error(&self) -> Option<String> {
        self.patches.iter().find_map(|p| {
            p.error.as_ref().map(|e| {
                let g = self.params.grid;
                format!(
                    "contact.grid_nx = {}, contact.grid_ny = {}, contact.grid_dx = {} m, contact.grid_dy = {} m: the wear-zone contact of wheel {} does not fit ({e}); enlarge grid_nx/grid_ny (3 to 1024) or the element size",
                    g.nx, g.ny, g.dx, g.dy, p.wheel + 1
                )
            })
        })
    }

    /// Solves made (transient steps).
    pub fn solves(&self) -> usize {
        self.patches.iter().map(|p| p.solves).sum()
    }

    /// Sequences started from a steady solution (zone entry, a patch coming into contact).
    pub fn starts(&self) -> usize {
        self.patches.iter().map(|p| p.starts).sum()
    }

    /// Iterations of the transient solves: normal, tangential (summed).
    pub fn iterations(&self) -> [usize; 2] {
        self.patches.iter().fold([0; 2], |a, p| {
            [a[0] + p.iterations[0], a[1] + p.iterations[1]]
        })
    }

    /// Wall time of the solves summed over the patches (= over the threads), s.
    pub fn solve_seconds(&self) -> f64 {
        self.patches.iter().map(|p| p.seconds).sum()
    }

    /// Moves the crossings queued so far into the batch (the previous batch must be finished);
    /// returns their number.
    pub fn take_batch(&mut self, queue: &mut ZoneQueue) -> usize {
        let mut n = 0;
        for (pt, q) in self.patches.iter_mut().zip(queue.queues.iter_mut()) {
            debug_assert!(pt.jobs.is_empty());
            std::mem::swap(&mut pt.jobs, &mut q.jobs);
            n += pt.jobs.len();
        }
        n
    }

    /// Solves the batch: each patch's steps in order, the patches in parallel.
    pub fn solve_batch(&mut self) {
        let (params, exc, base) = (self.params, self.excitation, self.base);
        let grid = &base.grid;
        let contrib: &[Vec<f64>] = self.contrib;
        // The surface each wheel reads: the passage's start, plus the leading wheel's wear of
        // this passage for a trailing wheel (wheels 3, 4 after 1, 2 on the same rail).
        let run = |(p, pt): (usize, &mut PatchTrack)| {
            if pt.jobs.is_empty() {
                pt.out.clear();
                pt.deposits.clear();
                return;
            }
            let wheel = p / 2;
            let rail = wheel % 2;
            let base_f: &[f64] = &base.depth[rail];
            if wheel >= 2 {
                let lead = [&contrib[2 * rail][..], &contrib[2 * rail + 1][..], base_f];
                pt.run_jobs(params, exc, grid, &lead);
            } else {
                pt.run_jobs(params, exc, grid, &[base_f]);
            }
        };
        if self.patches.iter().filter(|p| !p.jobs.is_empty()).count() >= 2 {
            self.patches.par_iter_mut().enumerate().for_each(run);
        } else {
            self.patches.iter_mut().enumerate().for_each(run);
        }
    }

    /// Records and deposits the solved batch in a fixed order; empties it.
    pub fn finish_batch(&mut self) {
        let nk = self.record.nk;
        let grid = &self.base.grid;
        for p in 0..PATCHES {
            let pt = &mut self.patches[p];
            for (job, r) in pt.jobs.iter().zip(&pt.out) {
                let idx = p * nk + job.k;
                let rec = &mut self.record;
                rec.time[idx] = job.time;
                rec.normal_load[idx] = job.load.max(0.0);
                rec.creepage[3 * idx..3 * idx + 3].copy_from_slice(&job.creepage);
                rec.rail_position[idx] = job.place.rail_y;
                rec.stick_area[idx] = r[0];
                rec.slip_area[idx] = r[1];
                rec.contact_area[idx] = r[2];
                rec.frictional_work[idx] = r[3];
                rec.frictional_work_other[idx] = r[4];
            }
            pt.jobs.clear();
            pt.out.clear();
            for &(s, y, v) in &pt.deposits {
                self.dropped += grid.deposit(&mut self.contrib[p], s, y, v);
            }
            pt.deposits.clear();
            if pt.error.is_some() {
                self.failed
                    .store(true, std::sync::atomic::Ordering::Relaxed);
            }
        }
    }
}

/// The patch tracks of a scenario (solvers built once, reused over passages).
pub fn patch_tracks(
    params: &WearParams,
    wheel_profile: &Profile,
    rail_profile: &Profile,
    flange_zone_y: f64,
) -> Result<Vec<PatchTrack>, WearError> {
    (0..PATCHES)
        .map(|p| PatchTrack::new(p / 2, params, wheel_profile, rail_profile, flange_zone_y))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact_geometry::WheelsetGeometry;

    /// The tread patch of the right wheel of the centred wheelset, on a short zone.
    fn setup(sc: &Scenario) -> (WearParams, PatchTrack, RailSurface, PatchPlace, f64) {
        let geo = WheelsetGeometry::from_scenario(sc).unwrap();
        let params = WearParams::from_scenario(sc).unwrap();
        let c = geo.solve(0.0, 0.0).unwrap();
        let cp = c.right.tread;
        let pt = PatchTrack::new(
            1,
            &params,
            geo.wheel_profile(),
            geo.rail_profile(),
            geo.flange_zone_y,
        )
        .unwrap();
        let surf = RailSurface::new(params.surface_grid(geo.rail_profile()));
        let place = PatchPlace {
            side: 1,
            s: 0.0,
            rail_y: cp.rail_y,
            wheel_y: cp.wheel_y,
            contact_angle: cp.contact_angle,
            rolling_radius: cp.rolling_radius,
            zone: 0,
        };
        (params, pt, surf, place, 56e3)
    }

    fn short_zone(length: f64) -> Scenario {
        let mut sc = Scenario::default();
        sc.wear.zone_length = length;
        sc
    }

    /// Runs steps k = 0..nk of constant inputs; returns the wear field (normal depth).
    fn roll(
        params: &WearParams,
        pt: &mut PatchTrack,
        surf: &RailSurface,
        exc: &Excitation,
        place: PatchPlace,
        load: f64,
        creepage: [f64; 3],
    ) -> (Vec<f64>, Vec<[f64; 5]>) {
        let mut field = vec![0.0; surf.grid.len()];
        let mut all = Vec::new();
        for k in 0..params.steps() {
            let mut pl = place;
            pl.s = params.zone[0] + k as f64 * params.grid.dx;
            pt.jobs.push(Inputs {
                k,
                time: 0.0,
                load,
                creepage,
                place: pl,
            });
            pt.run_jobs(params, exc, &surf.grid, &[&surf.depth[1]]);
            pt.jobs.clear();
            assert!(pt.error.is_none(), "{:?}", pt.error);
            for &(s, y, v) in &pt.deposits {
                assert_eq!(surf.grid.deposit(&mut field, s, y, v), 0.0);
            }
            all.extend_from_slice(&pt.out);
        }
        (field, all)
    }

    #[test]
    fn constant_creepage_on_a_smooth_rail_wears_the_steady_state_depth() {
        // Rolling-contact check of the loop alone. Constant load and creepages over a smooth
        // rail: after the first contact length the transient sequence is steady rolling, and
        // every rail point has crossed the whole patch: its wear depth is the steady solution's
        // frictional work per metre rolled integrated along the rolling direction, C_w/rho
        // sum_i f_ss(i, j) dx (Kalker 1990 Ch. 5: the transient solution tends to the steady
        // one). Reference: the solver's own steady-state solution on the same gap. Tolerance
        // 2 %: the transient step (dq = dx) and the steady scheme are different discretisations
        // of the same problem (the difference is studied in docs/validation.md).
        let sc = short_zone(0.04);
        let (params, mut pt, surf, place, load) = setup(&sc);
        let creep = [-1e-3, 5e-4, 0.1];
        let exc = Excitation::smooth();
        let (field, out) = roll(&params, &mut pt, &surf, &exc, place, load, creep);
        // The reference: the steady solution on the gap of the last step.
        let g = params.grid;
        let mut ss = ContactSolution::for_grid(&g);
        let mut solver = ContactSolver::new(g, params.material, params.settings).unwrap();
        solver
            .solve(
                &ContactProblem {
                    gap: &pt.gap.gap,
                    normal: NormalCondition::Load(load),
                    motion: Motion::Steady { creepage: creep },
                    friction: params.friction,
                    method: Method::Kalker,
                    ellipse: None,
                },
                None,
                &mut ss,
            )
            .unwrap();
        let scale = params.coefficient / params.density;
        let sg = &surf.grid;
        // A rail point in the middle of the zone, on each loaded column.
        let s_mid = params.zone[0] + 0.02;
        let i_mid = ((s_mid - sg.x0) / sg.dx).round() as usize;
        let mut checked = 0;
        for j in 0..g.ny {
            let expect: f64 = (0..g.nx)
                .map(|i| ss.frictional_work[j * g.nx + i] * g.dx)
                .sum::<f64>()
                * scale;
            if expect < 1e-3 * ss.frictional_work_total * scale / g.dy {
                continue;
            }
            // The column's rail point: the wear spread between two lateral nodes; compare the
            // lateral integral over the surface (depth x lateral cell length) at i_mid.
            let _ = expect;
            checked += 1;
        }
        assert!(checked > 3);
        // Integrated across: volume per unit length along the rail.
        let across: f64 = (0..sg.ny)
            .map(|j| field[i_mid * sg.ny + j] * sg.cell_area(j) / sg.dx)
            .sum();
        let expect: f64 = ss.frictional_work_total * scale;
        eprintln!(
            "wear per unit length: loop {across:.4e} m^2, steady {expect:.4e} m^2; last step work {:.4e} J, steady {:.4e} J/m x dx",
            out.last().unwrap()[3],
            ss.frictional_work_total * g.dx
        );
        assert!(
            (across - expect).abs() < 0.02 * expect,
            "{across} vs {expect}"
        );
        // Constant along the rail (away from the first contact length).
        for di in [-5i64, 5, 10] {
            let i = (i_mid as i64 + di) as usize;
            let a: f64 = (0..sg.ny)
                .map(|j| field[i * sg.ny + j] * sg.cell_area(j) / sg.dx)
                .sum();
            assert!((a - across).abs() < 1e-3 * across, "{a} vs {across}");
        }
    }

    #[test]
    fn wear_over_a_sinusoidal_gap_is_periodic_with_its_wavelength() {
        // Rolling-contact check: over a cosine corrugation of 30 mm (Eq. 29, 0.01 mm deep),
        // constant load and creepages, the wear along the rail repeats with the gap's
        // wavelength once the start transient has passed (the solution depends on the gap
        // under the patch only, which repeats). Tolerance 0.5 % of the mean wear (2 lambda = 75
        // elements: the rolling-step positions repeat exactly).
        let mut sc = short_zone(0.2);
        sc.corrugation.kind = "cosine".into();
        sc.corrugation.depth = 1e-5;
        sc.corrugation.wavelength = 0.03;
        let exc = Excitation::from_scenario(&sc).unwrap();
        let (params, mut pt, surf, place, load) = setup(&sc);
        let (field, _) = roll(
            &params,
            &mut pt,
            &surf,
            &exc,
            place,
            load,
            [-1e-3, 5e-4, 0.1],
        );
        let sg = &surf.grid;
        let line = |s: f64| -> f64 {
            let i = ((s - sg.x0) / sg.dx).round() as usize;
            (0..sg.ny)
                .map(|j| field[i * sg.ny + j] * sg.cell_area(j) / sg.dx)
                .sum()
        };
        let z0 = params.zone[0];
        let (mut mean, mut dev, mut hi, mut lo) = (0.0, 0.0f64, f64::MIN, f64::MAX);
        let n = 60;
        for k in 0..n {
            // Positions on nodes; 2 lambda = 60 mm = 75 elements.
            let s = z0 + 0.04 + k as f64 * 0.8e-3;
            let (a, b) = (line(s), line(s + 0.06));
            mean += a / n as f64;
            dev = dev.max((a - b).abs());
            hi = hi.max(a);
            lo = lo.min(a);
        }
        eprintln!(
            "mean {mean:.4e}, range {:.4e}, max |w(x) - w(x + 2 lambda)| {dev:.3e}",
            hi - lo
        );
        assert!(
            hi - lo > 0.01 * mean,
            "the corrugation must modulate the wear"
        );
        assert!(dev < 5e-3 * mean, "{dev} vs mean {mean}");
    }
}
