//! One body on several threads: [`simulate_with`] runs a head path as a wavefront over steps
//! and links.
//!
//! With the head path known in advance, link `i` of step `t + 1` needs only the joints of step
//! `t + 1` in front of it (its anchor, and the one before for a joint limit) and its own two
//! joints after step `t`. So step `t + 1` can follow a little behind step `t` on another
//! thread: the threads take the steps in turn, each walking its step's links in blocks, and a
//! block only once the step before has finished that block.
//!
//! The result is the serial run's to the bit: every link step is the same function of the
//! same inputs (the chain's own [`LinkRule`], its per-link broad-phase caches, which answer
//! exactly whoever asks), the step reports are sums and minima. A step that the serial run
//! would not make in one piece (the tunnelling guard flags a link, or it fails: any error)
//! stops the wavefront before it; that step is made by [`Chain::step`] itself from the state
//! before it, and the wavefront starts again after it.

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex, MutexGuard, PoisonError};
use std::time::Duration;

use crate::chain::{contact_count, Chain, Guard, LinkRule, StepReport};
use crate::error::{Error, SimulationError};
use crate::link_step::LinkStepStatus;
use crate::math::{Point, Real, DIM};
use crate::scene::{NearCache, Scene};
use crate::trajectory::{begin, simulate, Trajectory};

/// Bodies with fewer links than this run serially: the threads would wait on each other more
/// than they work (`benches/clutter.rs`, group `wavefront`).
pub const PARALLEL_MIN_LINKS: usize = 2_000;

/// How [`simulate_with`] runs a head path.
///
/// ```
/// # use hypersnake2d::SimulateOptions;
/// assert_eq!(SimulateOptions::default().threads, 1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SimulateOptions {
    /// Threads to run the body on (at least 1; 1, the default, runs serially). Bodies of fewer
    /// than `min_links` links, and paths of one step, run serially whatever this says.
    pub threads: usize,
    /// The fewest links for which several threads are used. Default [`PARALLEL_MIN_LINKS`].
    pub min_links: usize,
}

impl Default for SimulateOptions {
    fn default() -> Self {
        Self {
            threads: 1,
            min_links: PARALLEL_MIN_LINKS,
        }
    }
}

/// [`simulate`] on `options.threads` threads: the same trajectory, the same error and partial
/// trajectory, the chain left in the same state, to the bit.
///
/// ```
/// # use hypersnake2d::{simulate, simulate_with, Chain, Point, Scene, SimulateOptions, Superquadric, Vector};
/// let scene = Scene::new(vec![Superquadric::superellipse(Point::new(3.0, 0.5), 0.0, [0.4, 0.4], 1.0).unwrap()]);
/// let chain = Chain::straight(Point::origin(), -Vector::x(), 50.0, 500).unwrap();
/// let path: Vec<Point> = (1..=100).map(|k| Point::new(0.05 * k as f64, 0.0)).collect();
/// let options = SimulateOptions { threads: 2, min_links: 0 };
/// let parallel = simulate_with(&scene, &mut chain.clone(), &path, &options).unwrap();
/// let serial = simulate(&scene, &mut chain.clone(), &path).unwrap();
/// assert_eq!(parallel, serial);
/// ```
// The error carries the completed trajectory on purpose: a failed run keeps its work.
#[allow(clippy::result_large_err)]
pub fn simulate_with(
    scene: &Scene,
    chain: &mut Chain,
    path: &[Point],
    options: &SimulateOptions,
) -> Result<Trajectory, SimulationError> {
    if options.threads == 0 {
        return Err(SimulationError {
            error: Error::InvalidSetting {
                field: "threads",
                value: 0.0,
                expected: "at least 1",
            },
            completed: Trajectory::starting_from(chain, 0),
        });
    }
    if options.threads == 1 || chain.links() < options.min_links.max(1) || path.len() < 2 {
        return simulate(scene, chain, path);
    }
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
    {
        Ok(pool) => pool,
        // No threads to be had: the serial run is the same run.
        Err(_) => return simulate(scene, chain, path),
    };
    let trajectory = begin(scene, chain, path)?;
    let links = chain.links();
    let row = (links + 1) * DIM;
    let mut positions = trajectory.into_parts().0;
    positions.resize((path.len() + 1) * row, 0.0);
    let mut reports = vec![StepReport::default(); path.len()];
    let mut contacts = vec![0_u8; path.len() * links];
    // Rows 0..=done are made.
    let mut done = 0;
    loop {
        let mut near = chain.take_near_caches();
        let stop = Wavefront {
            scene,
            chain,
            path,
            start: done,
            threads: options.threads,
        }
        .run(
            &pool,
            &mut near,
            &mut positions,
            &mut reports,
            &mut contacts,
        );
        chain.put_near_caches(near);
        let made = stop - 1;
        if made > done {
            let last = &contacts[(made - 1) * links..made * links];
            chain.set_state(
                &positions[made * row..(made + 1) * row],
                Some(last),
                made - done,
            );
            done = made;
        }
        if stop > path.len() {
            break;
        }
        match chain.step(scene, &path[stop - 1]) {
            Ok(report) => {
                for (slot, point) in positions[stop * row..(stop + 1) * row]
                    .chunks_exact_mut(DIM)
                    .zip(chain.positions())
                {
                    slot.copy_from_slice(point.coords.as_slice());
                }
                contacts[(stop - 1) * links..stop * links].copy_from_slice(chain.link_contacts());
                reports[stop - 1] = report;
                done = stop;
            }
            Err(error) => {
                positions.truncate((done + 1) * row);
                reports.truncate(done);
                contacts.truncate(done * links);
                return Err(SimulationError {
                    error,
                    completed: Trajectory::from_parts(links, positions, reports, contacts),
                });
            }
        }
    }
    Ok(Trajectory::from_parts(links, positions, reports, contacts))
}

/// One run of the wavefront: the rows (states after each step) after `start`, whose state is
/// the chain's.
struct Wavefront<'a> {
    scene: &'a Scene,
    chain: &'a Chain,
    path: &'a [Point],
    start: usize,
    threads: usize,
}

/// How a thread's step ended.
enum Row {
    Done,
    /// The serial run would split it or fail in it: the wavefront stops before it.
    Stop,
    /// A step before it stopped the wavefront.
    Aborted,
}

/// What one step writes of the trajectory: its joints (flat), its links' contacts, its report.
type RowOut<'a> = (&'a mut [Real], &'a mut [u8], &'a mut StepReport);

/// A lock that a panic elsewhere has not made unusable (the panic itself reaches the caller).
fn lock<T>(mutex: &Mutex<T>) -> MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(PoisonError::into_inner)
}

impl Wavefront<'_> {
    /// Makes rows `start + 1 ..` on the pool's threads until the path ends or a row must be
    /// made serially; returns that row (`path.len() + 1` when none). Every row before it is
    /// written to `positions`, `reports` and `contacts`; the caches `near` are the chain's.
    fn run(
        &self,
        pool: &rayon::ThreadPool,
        near: &mut [NearCache],
        positions: &mut [Real],
        reports: &mut [StepReport],
        contacts: &mut [u8],
    ) -> usize {
        let links = self.chain.links();
        let row = (links + 1) * DIM;
        // About 16 blocks a row: a step follows close behind the one before, and the threads
        // meet rarely.
        let block = (links / 16).clamp(8, 4096);
        let blocks = links.div_ceil(block);
        // Rows in flight lie within `threads` consecutive steps, each reading the row before:
        // `threads + 2` slots keep the row the next serial step starts from intact.
        let slots = self.threads + 2;
        let start = self.start;
        let ring: Vec<Vec<Mutex<Vec<Point>>>> = (0..slots)
            .map(|slot| {
                (0..blocks)
                    .map(|b| {
                        let followers = &self.chain.positions()[1 + b * block..];
                        let count = block.min(links - b * block);
                        let seed = slot == start % slots;
                        Mutex::new(if seed {
                            followers[..count].to_vec()
                        } else {
                            vec![Point::origin(); count]
                        })
                    })
                    .collect()
            })
            .collect();
        // Row r's progress in its slot: r (blocks + 1) + the blocks done, so that a slot's
        // value only grows as later rows take it over.
        let per_row = blocks as u64 + 1;
        let progress: Vec<Progress> = (0..slots)
            .map(|slot| {
                let seeded = slot == start % slots;
                Progress::new(if seeded {
                    start as u64 * per_row + blocks as u64
                } else {
                    0
                })
            })
            .collect();
        let stop = AtomicUsize::new(usize::MAX);
        let caches: Vec<Mutex<&mut [NearCache]>> = near.chunks_mut(block).map(Mutex::new).collect();
        let rows: Vec<Mutex<RowOut<'_>>> = positions[(start + 1) * row..]
            .chunks_exact_mut(row)
            .zip(contacts[start * links..].chunks_exact_mut(links))
            .zip(reports[start..].iter_mut())
            .map(|((p, c), r)| Mutex::new((p, c, r)))
            .collect();
        let rule = self.chain.link_rule();
        let guard = Guard::new(
            self.scene,
            self.chain.solver().settings(),
            self.chain.max_substeps() > 1,
        );
        let shared = Shared {
            ring: &ring,
            progress: &progress,
            stop: &stop,
            caches: &caches,
            rows: &rows,
            rule,
            guard,
            block,
            per_row,
        };
        pool.broadcast(|context| {
            let mut worker = Worker {
                wavefront: self,
                shared: &shared,
                solver: self.chain.solver().clone(),
                sweep_near: Vec::with_capacity(16),
            };
            let mut r = start + 1 + context.index();
            while r <= self.path.len() && stop.load(Ordering::Acquire) > r {
                match worker.row(r) {
                    Row::Done => r += self.threads,
                    Row::Stop => {
                        stop.fetch_min(r, Ordering::SeqCst);
                        // Threads asleep on a later row must see it.
                        progress.iter().for_each(|slot| slot.wake());
                        break;
                    }
                    Row::Aborted => break,
                }
            }
        });
        stop.load(Ordering::Acquire).min(self.path.len() + 1)
    }
}

/// What the threads of one run share.
struct Shared<'a, 'b> {
    ring: &'a [Vec<Mutex<Vec<Point>>>],
    progress: &'a [Progress],
    stop: &'a AtomicUsize,
    caches: &'a [Mutex<&'b mut [NearCache]>],
    rows: &'a [Mutex<RowOut<'b>>],
    rule: LinkRule<'a>,
    guard: Guard,
    block: usize,
    per_row: u64,
}

/// One thread of a run.
struct Worker<'a, 'b, 'c> {
    wavefront: &'a Wavefront<'a>,
    shared: &'a Shared<'b, 'c>,
    solver: crate::link_step::LinkStepSolver,
    sweep_near: Vec<u32>,
}

impl Worker<'_, '_, '_> {
    /// Makes row `r` (the state after step `r` of the path) as an unsplit step, or says why
    /// not.
    fn row(&mut self, r: usize) -> Row {
        let Wavefront {
            scene,
            chain,
            path,
            start,
            ..
        } = *self.wavefront;
        let shared = self.shared;
        let slots = shared.ring.len();
        let step = chain.steps_taken() + (r - start);
        let head = path[r - 1];
        let head_old = if r - 1 == start {
            chain.positions()[0]
        } else {
            path[r - 2]
        };
        if chain.check_head(scene, &head, step).is_err() {
            return Row::Stop;
        }
        let mut out = lock(&shared.rows[r - start - 1]);
        let (joints, link_contacts, report_slot) = &mut *out;
        joints[..DIM].copy_from_slice(head.coords.as_slice());
        let mut report = StepReport {
            min_clearance: Real::INFINITY,
            substeps: 1,
            ..StepReport::default()
        };
        let (before, after) = (&shared.ring[(r - 1) % slots], &shared.ring[r % slots]);
        let mut anchor = head;
        let mut anchor_front = head;
        let mut front_old = head_old;
        let mut anchor_moved_squared = (head - head_old).norm_squared();
        for (b, (old_block, new_block)) in before.iter().zip(after).enumerate() {
            let needed = (r as u64 - 1) * shared.per_row + b as u64 + 1;
            if !self.wait(&shared.progress[(r - 1) % slots], needed, r) {
                return Row::Aborted;
            }
            let old_block = lock(old_block);
            let mut new_block = lock(new_block);
            let mut caches = lock(&shared.caches[b]);
            for (i, old_position) in old_block.iter().enumerate() {
                let link = b * shared.block + i;
                let outcome = shared.rule.solve(
                    &mut self.solver,
                    &mut caches[i],
                    scene,
                    link,
                    &front_old,
                    old_position,
                    &anchor,
                    &anchor_front,
                );
                match outcome.status {
                    LinkStepStatus::Infeasible | LinkStepStatus::Unconverged => return Row::Stop,
                    LinkStepStatus::Fallback => report.fallbacks += 1,
                    LinkStepStatus::Free | LinkStepStatus::Contact => {}
                }
                let moved_squared = (outcome.position - old_position).norm_squared();
                if shared.guard.may_matter(anchor_moved_squared, moved_squared)
                    && shared
                        .guard
                        .certify(
                            scene,
                            [front_old, *old_position],
                            [anchor, outcome.position],
                            &caches[i],
                            &mut self.sweep_near,
                        )
                        .is_some()
                {
                    // The serial step splits here (a first level of splitting always may).
                    return Row::Stop;
                }
                new_block[i] = outcome.position;
                joints[(link + 1) * DIM..(link + 2) * DIM]
                    .copy_from_slice(outcome.position.coords.as_slice());
                link_contacts[link] = contact_count(&outcome);
                report.add_link(&outcome);
                anchor_moved_squared = moved_squared;
                front_old = *old_position;
                anchor_front = anchor;
                anchor = outcome.position;
            }
            drop((old_block, new_block, caches));
            shared.progress[r % slots].publish(r as u64 * shared.per_row + b as u64 + 1);
        }
        **report_slot = report;
        Row::Done
    }

    /// Waits until `progress` reaches `needed`; `false` when the wavefront stops before row
    /// `r` meanwhile. Spins a little (the step before is usually a block ahead), then sleeps
    /// until woken, so that a thread waiting for one that the system has put aside does not
    /// take its core.
    fn wait(&self, progress: &Progress, needed: u64, r: usize) -> bool {
        let stopped = || self.shared.stop.load(Ordering::SeqCst) < r;
        for _ in 0..SPINS {
            if progress.value.load(Ordering::Acquire) >= needed {
                return true;
            }
            if stopped() {
                return false;
            }
            std::hint::spin_loop();
        }
        progress.sleep_until(needed, stopped)
    }
}

/// Spins before a thread waiting on another sleeps.
const SPINS: u32 = 2_000;

/// A row's progress in its slot of the ring, and the means to sleep until it grows.
struct Progress {
    value: AtomicU64,
    sleepers: AtomicUsize,
    lock: Mutex<()>,
    grown: Condvar,
}

impl Progress {
    fn new(value: u64) -> Self {
        Self {
            value: AtomicU64::new(value),
            sleepers: AtomicUsize::new(0),
            lock: Mutex::new(()),
            grown: Condvar::new(),
        }
    }

    /// Sets the progress, waking any thread asleep on it.
    fn publish(&self, value: u64) {
        // Sequentially consistent with `sleep_until`'s count and read: either the sleeper sees
        // the value, or this sees the sleeper.
        self.value.store(value, Ordering::SeqCst);
        if self.sleepers.load(Ordering::SeqCst) > 0 {
            self.wake();
        }
    }

    fn wake(&self) {
        let _held = lock(&self.lock);
        self.grown.notify_all();
    }

    /// Sleeps until the progress reaches `needed` (`true`) or `stopped()` (`false`).
    fn sleep_until(&self, needed: u64, stopped: impl Fn() -> bool) -> bool {
        self.sleepers.fetch_add(1, Ordering::SeqCst);
        let mut held = lock(&self.lock);
        let reached = loop {
            if self.value.load(Ordering::SeqCst) >= needed {
                break true;
            }
            if stopped() {
                break false;
            }
            // A bounded sleep: woken by `publish`, or back to look in any case.
            held = self
                .grown
                .wait_timeout(held, Duration::from_millis(1))
                .unwrap_or_else(PoisonError::into_inner)
                .0;
        };
        drop(held);
        self.sleepers.fetch_sub(1, Ordering::SeqCst);
        reached
    }
}
