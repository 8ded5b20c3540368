//! A fixed-step co-simulation master: slaves wired output → input by name, external signals, and the
//! canonical step of design.md §3.
//!
//! At each communication point t_n = t0 + n·h the slaves are visited in the order they were added.
//! For each slave: set its inputs whose source is an external signal or an *earlier* slave (already
//! evaluated at t_n), then read its outputs. Inputs fed by the same or a *later* slave are set once
//! every slave has been read. Then every slave does its step over [t_n, t_n + h) (`fmi2DoStep`,
//! `fmi3DoStep`: the calls below are named as FMI 2.0's, FMI 3.0's are the same). With the order
//! [plant, controller] this is exactly: get plant outputs → set controller inputs → get M → set plant
//! M and D(t_n) → step both — correct because the plant has no direct feedthrough.
//!
//! Fewer calls where the `ModelStructure` allows: an input that would be set before its slave is
//! read is set with the late inputs instead (one `fmi2SetReal` per slave and step) when no output
//! the master reads from that slave depends on it and it carries no noise (so the noise draws keep
//! their order). The plant's D(t_n) thus goes with M: two `fmi2SetReal` per step, not three.
//!
//! Recorded columns that are inputs fed by a noise-free connection or an external signal are taken
//! from the value the master sets (its source), not read back from the slave.
//!
//! Per step the loop copies ranges, not single values: the external signals are placed in the step's
//! value buffer where the fewest ranges are copied, an input group whose values lie consecutively in
//! that buffer (with no noise) is set straight from it, empty groups make no call, and each recorded
//! row is written in place into a buffer sized for the whole run.

use std::collections::HashMap;

use super::slave::Slave;
use super::CosimError;
use crate::model::noise::Gaussian;

/// Where a connected input gets its value.
#[derive(Debug, Clone, Copy)]
enum Source {
    /// Output `value` slot of the cache (filled when its slave is read).
    Output { slave: usize, slot: usize },
    /// External signal number `index`.
    External(usize),
}

impl Source {
    /// Where this source's value is in the step's value buffer laid out by `layout`.
    fn position(self, layout: &Layout) -> usize {
        match self {
            Source::Output { slot, .. } => layout.slot_position[slot],
            Source::External(i) => layout.externals + i,
        }
    }
}

/// Where [`Master::run`] keeps the values of one step, in one buffer: the values read from the
/// slaves, slave by slave in visiting order (so that each slave's `fmi2GetReal` writes straight into
/// its range), with the external signals as one block between two slaves' ranges (so that the
/// externals closure fills one range). Where that block goes is chosen by [`Master::prepare`]: an
/// input group whose values are consecutive in the buffer is set straight from it, and the copies
/// that remain are of ranges, not single values.
struct Layout {
    /// Position in the buffer of each read slot (index into [`Master::reads`]).
    slot_position: Vec<usize>,
    /// Where the external signals start.
    externals: usize,
    /// The buffer's length.
    len: usize,
}

impl Layout {
    /// The layout with the external signals placed before the reads of slave `externals_before`
    /// (after every read when it is the number of slaves).
    fn new(m: &Master, externals_before: usize) -> Self {
        let mut slot_position = vec![0; m.reads.len()];
        let mut next = 0;
        let mut externals = 0;
        for i in 0..=m.slaves.len() {
            if i == externals_before {
                externals = next;
                next += m.externals.len();
            }
            for (k, _) in m.reads.iter().enumerate().filter(|(_, r)| r.0 == i) {
                slot_position[k] = next;
                next += 1;
            }
        }
        Layout {
            slot_position,
            externals,
            len: next,
        }
    }
}

/// A range of consecutive values copied from the step's value buffer.
#[derive(Debug, Clone, Copy)]
struct Run {
    /// Where the range starts in the buffer copied from.
    from: usize,
    /// Where it goes in the buffer copied into.
    to: usize,
    len: usize,
}

/// Positions to copy out of the step's value buffer, merged into ranges of consecutive positions, so
/// that the copies in the loop are one slice copy (and one bounds check) per range.
struct Gather {
    runs: Vec<Run>,
    /// The number of positions (the length of the buffer gathered into).
    len: usize,
}

impl Gather {
    /// # Panics
    /// If a position is not below `bound`.
    fn new(positions: &[usize], bound: usize) -> Self {
        assert!(positions.iter().all(|&p| p < bound), "gather position out of range");
        let mut runs: Vec<Run> = Vec::new();
        for (to, &from) in positions.iter().enumerate() {
            match runs.last_mut() {
                Some(r) if r.from + r.len == from => r.len += 1,
                _ => runs.push(Run { from, to, len: 1 }),
            }
        }
        Gather {
            runs,
            len: positions.len(),
        }
    }

    /// Copies the values at the positions, in order, into `into`: one slice copy per range.
    ///
    /// # Panics
    /// If `from` is shorter than the `bound` the positions were checked against, or `into` is not as
    /// long as the number of positions.
    #[inline]
    fn copy(&self, from: &[f64], into: &mut [f64]) {
        assert_eq!(into.len(), self.len, "gather into a buffer of another length");
        for r in &self.runs {
            into[r.to..r.to + r.len].copy_from_slice(&from[r.from..r.from + r.len]);
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Link {
    source: Source,
    slave: usize,
    vr: u32,
    /// Standard deviation of additive Gaussian noise on this connection (0 = none, no draw).
    noise_std: f64,
}

/// A recorded time series: `time` first, then one column per recorded variable.
#[derive(Debug, Clone, Default)]
pub struct Recording {
    pub columns: Vec<String>,
    /// Row-major samples, `columns.len()` values per row.
    pub data: Vec<f64>,
}

impl Recording {
    pub fn rows(&self) -> usize {
        if self.columns.is_empty() {
            0
        } else {
            self.data.len() / self.columns.len()
        }
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.columns.iter().position(|c| c == name)?;
        Some(self.data.iter().skip(j).step_by(self.columns.len()).copied().collect())
    }
}

/// Slaves, their connections, external inputs and recorded variables.
#[derive(Default)]
pub struct Master {
    slaves: Vec<Slave>,
    names: HashMap<String, usize>,
    links: Vec<Link>,
    /// (slave, vr) of every value read at each step; links and columns point into it.
    reads: Vec<(usize, u32)>,
    /// Recorded columns: name, slave, value reference (resolved to a source when the run starts).
    columns: Vec<(String, usize, u32)>,
    externals: Vec<String>,
    /// The noise of noisy connections: one draw per noisy input per step, in the order the inputs
    /// were connected (see [`crate::model::noise`]).
    noise: Option<Gaussian>,
}

impl Master {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a slave; its instance name is how variables are addressed: `"<instance>.<variable>"`.
    pub fn add(&mut self, slave: Slave) -> usize {
        let i = self.slaves.len();
        self.names.insert(slave.name().to_owned(), i);
        self.slaves.push(slave);
        i
    }

    pub fn slave_mut(&mut self, instance: &str) -> Result<&mut Slave, CosimError> {
        let i = self.index(instance)?;
        Ok(&mut self.slaves[i])
    }

    fn index(&self, instance: &str) -> Result<usize, CosimError> {
        self.names
            .get(instance)
            .copied()
            .ok_or_else(|| CosimError::UnknownSlave(instance.into()))
    }

    /// Splits `"instance.variable"` and resolves it to (slave, value reference) of a Real.
    fn resolve(&self, path: &str) -> Result<(usize, u32), CosimError> {
        let (inst, var) = path
            .split_once('.')
            .ok_or_else(|| CosimError::Wiring(format!("{path:?} is not of the form \"instance.variable\"")))?;
        let i = self.index(inst)?;
        Ok((i, self.slaves[i].real_vr(var)?))
    }

    fn slot(&mut self, slave: usize, vr: u32) -> usize {
        if let Some(k) = self.reads.iter().position(|r| *r == (slave, vr)) {
            return k;
        }
        self.reads.push((slave, vr));
        self.reads.len() - 1
    }

    /// Connects output `from` to input `to` (both `"instance.variable"`).
    pub fn connect(&mut self, from: &str, to: &str) -> Result<(), CosimError> {
        self.connect_noisy(from, to, 0.0)
    }

    /// Connects with additive Gaussian noise of standard deviation `noise_std` (seeded by [`Master::seed`]).
    pub fn connect_noisy(&mut self, from: &str, to: &str, noise_std: f64) -> Result<(), CosimError> {
        let (src, src_vr) = self.resolve(from)?;
        let (dst, vr) = self.resolve(to)?;
        let slot = self.slot(src, src_vr);
        self.check_unconnected(dst, vr, to)?;
        self.links.push(Link {
            source: Source::Output { slave: src, slot },
            slave: dst,
            vr,
            noise_std,
        });
        Ok(())
    }

    /// Declares an external signal feeding input `to`; returns its index in the externals closure.
    pub fn external(&mut self, to: &str) -> Result<usize, CosimError> {
        let (dst, vr) = self.resolve(to)?;
        self.check_unconnected(dst, vr, to)?;
        let index = self.externals.len();
        self.externals.push(to.to_owned());
        self.links.push(Link {
            source: Source::External(index),
            slave: dst,
            vr,
            noise_std: 0.0,
        });
        Ok(index)
    }

    fn check_unconnected(&self, slave: usize, vr: u32, to: &str) -> Result<(), CosimError> {
        if self.links.iter().any(|l| l.slave == slave && l.vr == vr) {
            return Err(CosimError::Wiring(format!("input {to} is connected twice")));
        }
        Ok(())
    }

    /// Records `what` (`"instance.variable"`) under the column name `column`.
    pub fn record(&mut self, what: &str, column: &str) -> Result<(), CosimError> {
        if column == "time" || self.columns.iter().any(|(c, ..)| c == column) {
            return Err(CosimError::Wiring(format!("column {column:?} is recorded twice")));
        }
        let (s, vr) = self.resolve(what)?;
        self.columns.push((column.to_owned(), s, vr));
        Ok(())
    }

    /// Where recorded column (slave, vr) takes its value: the source of a noise-free connection or
    /// external signal into it, else a value read from the slave.
    fn recorded_source(&mut self, slave: usize, vr: u32) -> Source {
        let fed = self
            .links
            .iter()
            .find(|l| l.slave == slave && l.vr == vr && l.noise_std == 0.0);
        match fed {
            Some(link) => link.source,
            None => Source::Output {
                slave,
                slot: self.slot(slave, vr),
            },
        }
    }

    /// Where every recorded column is in the step's value buffer, and the step plan. The buffer is
    /// laid out once every value read is known (so the columns are resolved first), with the
    /// external signals where the fewest ranges are copied per step (the first such place).
    fn prepare(&mut self) -> (Gather, Plan) {
        let columns = self.columns.clone();
        let recorded: Vec<Source> = columns
            .iter()
            .map(|(_, slave, vr)| self.recorded_source(*slave, *vr))
            .collect();
        let planned = (0..=self.slaves.len()).map(|externals_before| {
            let plan = Plan::new(self, Layout::new(self, externals_before));
            let positions: Vec<usize> = recorded.iter().map(|s| s.position(&plan.layout)).collect();
            let gather = Gather::new(&positions, plan.layout.len);
            (gather.runs.len() + plan.copies(), gather, plan)
        });
        let (_, gather, plan) = planned
            .min_by_key(|(copies, ..)| *copies)
            .expect("at least one place for the externals");
        (gather, plan)
    }

    /// How [`Master::run`] will set the inputs, per slave in visiting order: (instance name, value
    /// references set before the slave is read, value references set after every slave has been
    /// read), each non-empty list being one `fmi2SetReal` per step.
    pub fn input_schedule(&mut self) -> Vec<(String, Vec<u32>, Vec<u32>)> {
        let (_, plan) = self.prepare();
        self.slaves
            .iter()
            .zip(plan.slaves)
            .map(|(s, p)| {
                (
                    s.name().to_owned(),
                    InputGroup::vrs_of(p.early),
                    InputGroup::vrs_of(p.late),
                )
            })
            .collect()
    }

    /// The value references read from each slave per step (one `fmi2GetReal` each when not empty).
    pub fn read_schedule(&mut self) -> Vec<(String, Vec<u32>)> {
        let (_, plan) = self.prepare();
        self.slaves
            .iter()
            .zip(plan.slaves)
            .map(|(s, p)| (s.name().to_owned(), p.read_vrs))
            .collect()
    }

    /// Seeds the noise generator of noisy connections (seed 0 if never called).
    pub fn seed(&mut self, seed: u64) {
        self.noise = Some(Gaussian::new(seed));
    }

    /// Sets up, initialises and runs all slaves for `n_steps` steps of `h` from `t0`.
    ///
    /// `externals(t, values)` fills the external signals at t. `progress(n)` is called every step.
    /// A failure in the steps is a [`CosimError::Stopped`] holding the rows recorded up to it.
    pub fn run(
        &mut self,
        t0: f64,
        h: f64,
        n_steps: usize,
        mut externals: impl FnMut(f64, &mut [f64]),
        mut progress: impl FnMut(usize),
    ) -> Result<Recording, CosimError> {
        let t_end = t0 + n_steps as f64 * h;
        for s in &mut self.slaves {
            s.enter_initialization(t0, t_end)?;
        }
        for s in &mut self.slaves {
            s.exit_initialization(t0)?;
        }
        // Everything a step needs is allocated here, once: the loop below allocates nothing, and
        // each step's recorded row is written in place.
        let columns = self.columns.clone();
        let (recorded, mut plan) = self.prepare();
        let mut values = vec![0.0; plan.layout.len];
        let width = self.columns.len() + 1;
        let mut data = vec![0.0; width * n_steps];
        let noise = self.noise.get_or_insert_with(|| Gaussian::new(0));
        let externals_at = plan.layout.externals..plan.layout.externals + self.externals.len();
        // Rows whose every value was recorded: what a run that stops keeps.
        let mut completed = 0;
        let steps = data.chunks_exact_mut(width).enumerate().try_for_each(|(n, row)| {
            let t = t0 + n as f64 * h;
            externals(t, &mut values[externals_at.clone()]);
            for (slave, sp) in self.slaves.iter_mut().zip(&mut plan.slaves) {
                if let Some(early) = &mut sp.early {
                    early.apply(slave, &values, noise, t)?;
                }
                if !sp.read_vrs.is_empty() {
                    slave.get_real(&sp.read_vrs, &mut values[sp.read_at..sp.read_at + sp.read_vrs.len()], t)?;
                }
            }
            for (slave, sp) in self.slaves.iter_mut().zip(&mut plan.slaves) {
                if let Some(late) = &mut sp.late {
                    late.apply(slave, &values, noise, t)?;
                }
            }
            let (time, rest) = row.split_first_mut().expect("a row holds the time");
            *time = t;
            recorded.copy(&values, rest);
            completed = n + 1;
            for s in &mut self.slaves {
                s.do_step(t, h)?;
            }
            progress(n + 1);
            Ok::<(), CosimError>(())
        });
        let columns = std::iter::once("time".to_owned())
            .chain(columns.into_iter().map(|(c, ..)| c))
            .collect();
        if let Err(error) = steps {
            data.truncate(completed * width);
            return Err(CosimError::Stopped {
                error: Box::new(error),
                partial: Box::new(Recording { columns, data }),
            });
        }
        let rec = Recording { columns, data };
        for s in &mut self.slaves {
            s.terminate()?;
        }
        Ok(rec)
    }
}

/// The inputs of one slave set in one `fmi2SetReal` call: where each value comes from. Only
/// non-empty groups are made (an empty one costs no call at all).
struct InputGroup {
    /// Where each input's value is in the step's value buffer, in the order of `vrs`.
    sources: Gather,
    /// The range of the step's value buffer that holds the values as they are set, when there is
    /// one: the sources are consecutive and no input gets noise. Then nothing is copied.
    direct: Option<std::ops::Range<usize>>,
    /// (index into `vrs`, standard deviation) of the inputs that get noise, in the order of `vrs`:
    /// the others are plain copies.
    noisy: Vec<(usize, f64)>,
    vrs: Vec<u32>,
    /// Buffer for the values (when not `direct`).
    values: Vec<f64>,
}

impl InputGroup {
    /// The group of `links` (indices into [`Master::links`]), or `None` when there are none.
    fn new(m: &Master, layout: &Layout, links: &[usize]) -> Option<Self> {
        if links.is_empty() {
            return None;
        }
        let links: Vec<Link> = links.iter().map(|&k| m.links[k]).collect();
        let positions: Vec<usize> = links.iter().map(|l| l.source.position(layout)).collect();
        let sources = Gather::new(&positions, layout.len);
        // `Gaussian::add_to` draws only for a positive standard deviation: the others need no call.
        let noisy: Vec<(usize, f64)> = (links.iter().enumerate())
            .filter(|(_, l)| l.noise_std > 0.0)
            .map(|(j, l)| (j, l.noise_std))
            .collect();
        let direct = match sources.runs[..] {
            [run] if noisy.is_empty() => Some(run.from..run.from + run.len),
            _ => None,
        };
        Some(InputGroup {
            sources,
            direct,
            noisy,
            vrs: links.iter().map(|l| l.vr).collect(),
            values: vec![0.0; links.len()],
        })
    }

    /// The value references of `group` (none for no group).
    fn vrs_of(group: Option<Self>) -> Vec<u32> {
        group.map(|g| g.vrs).unwrap_or_default()
    }

    /// The number of ranges copied per step.
    fn copies(&self) -> usize {
        if self.direct.is_some() {
            0
        } else {
            self.sources.runs.len()
        }
    }

    /// Sets the inputs from the step's value buffer, noise added in input order (one draw each).
    #[inline]
    fn apply(&mut self, slave: &mut Slave, from: &[f64], noise: &mut Gaussian, t: f64) -> Result<(), CosimError> {
        if let Some(range) = &self.direct {
            return slave.set_real(&self.vrs, &from[range.clone()], t);
        }
        self.sources.copy(from, &mut self.values);
        for &(j, std) in &self.noisy {
            self.values[j] = noise.add_to(self.values[j], std);
        }
        slave.set_real(&self.vrs, &self.values, t)
    }
}

/// Precomputed per-slave work of one step.
struct SlavePlan {
    /// Inputs set before the slave is read (an external or earlier source that a read output may
    /// depend on, or a noisy one).
    early: Option<InputGroup>,
    /// Inputs set after all slaves are read (same or later source, or no read output depends on them).
    late: Option<InputGroup>,
    read_vrs: Vec<u32>,
    /// Where the values of `read_vrs` go in the step's value buffer (that many from here).
    read_at: usize,
}

struct Plan {
    layout: Layout,
    slaves: Vec<SlavePlan>,
}

impl Plan {
    fn new(m: &Master, layout: Layout) -> Self {
        let slaves = (0..m.slaves.len())
            .map(|i| {
                let reads: Vec<(usize, u32)> = m
                    .reads
                    .iter()
                    .enumerate()
                    .filter(|(_, r)| r.0 == i)
                    .map(|(k, r)| (k, r.1))
                    .collect();
                let (early, late) = m.split_inputs(i, &reads);
                SlavePlan {
                    early: InputGroup::new(m, &layout, &early),
                    late: InputGroup::new(m, &layout, &late),
                    read_vrs: reads.iter().map(|r| r.1).collect(),
                    // The slave's reads are consecutive in the buffer (Layout::new), in this order.
                    read_at: reads.first().map_or(0, |r| layout.slot_position[r.0]),
                }
            })
            .collect();
        Self { layout, slaves }
    }

    /// The number of ranges the input groups copy per step.
    fn copies(&self) -> usize {
        let groups = self.slaves.iter().flat_map(|s| s.early.iter().chain(&s.late));
        groups.map(InputGroup::copies).sum()
    }
}

impl Master {
    /// The links into slave `i`, split into those set before it is read and those set after every
    /// slave has been read. A link must be early when its source is ready before slave `i` is read
    /// (an external or an earlier slave) and an output read from slave `i` may depend on it, or it
    /// carries noise; a link from the same or a later slave must be late.
    fn split_inputs(&self, i: usize, reads: &[(usize, u32)]) -> (Vec<usize>, Vec<usize>) {
        let slave = &self.slaves[i];
        let mine = (0..self.links.len()).filter(|k| self.links[*k].slave == i);
        mine.partition(|k| {
            let link = &self.links[*k];
            let ready = match link.source {
                Source::External(_) => true,
                Source::Output { slave, .. } => slave < i,
            };
            ready && (link.noise_std != 0.0 || reads.iter().any(|r| slave.depends_on(r.1, link.vr)))
        })
    }
}
