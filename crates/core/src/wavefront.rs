//! One body on several threads: [`simulate_with`] runs a head path as a wavefront over steps
//! and links.
//!
//! With the head path known in advance, link `i` of step `t + 1` needs only the joints of step
//! `t + 1` in front of it (its anchor, and the one before for a joint limit) and its own two
//! joints after step `t`. So step `t + 1` can follow a little behind step `t` on another
//! thread. The work is blocks of links: block `b` of step `t + 1` is ready once block `b - 1`
//! of that step and block `b` of step `t` are done, and every thread takes the lowest ready
//! block, of up to four steps a thread in flight.
//!
//! The result is the serial run's to the bit: every link step is the same function of the
//! same inputs (the chain's own [`LinkRule`], its per-link broad-phase caches, which answer
//! exactly whoever asks), the step reports are sums and minima. A step that the serial run
//! would not make in one piece (the tunnelling guard flags a link, or it fails: any error)
//! stops the wavefront before it; that step is made by [`Chain::step_interruptible`] itself
//! from the state before it, and the wavefront starts again after it. A caller's stop check is
//! asked on the calling thread while the others work (a signal handler may have to run there);
//! when it says to stop, the threads leave their blocks within 64 link steps, and the run ends
//! after the last whole row.

use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex, MutexGuard, PoisonError};
use std::time::Duration;

use crate::chain::{contact_count, Chain, Guard, LinkRule, StepReport};
use crate::error::{Error, SimulationError};
use crate::link_step::LinkStepStatus;
use crate::math::{Point, Real, DIM};
use crate::scene::{NearCache, Scene};
use crate::trajectory::{begin, follow_path, Trajectory};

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

/// [`simulate`](crate::simulate) on `options.threads` threads: the same trajectory, the same
/// error and partial trajectory, to the bit; `chain` is left as it is.
///
/// ```
/// # use hypersnake2d::{simulate, simulate_with, Chain, Point, Scene, SimulateOptions, Superquadric, Vector};
/// let scene = Scene::new(vec![Superquadric::superellipse(Point::new(3.0, 0.5), 0.0, [0.4, 0.4], 1.0).unwrap()]);
/// let chain = Chain::straight(Point::origin(), -Vector::x(), 50.0, 500).unwrap();
/// let path: Vec<Point> = (1..=100).map(|k| Point::new(0.05 * k as f64, 0.0)).collect();
/// let options = SimulateOptions { threads: 2, min_links: 0 };
/// let parallel = simulate_with(&scene, &chain, &path, &options).unwrap();
/// let serial = simulate(&scene, &chain, &path).unwrap();
/// assert_eq!(parallel, serial);
/// ```
// The error carries the completed trajectory on purpose: a failed run keeps its work.
#[allow(clippy::result_large_err)]
pub fn simulate_with(
    scene: &Scene,
    chain: &Chain,
    path: &[Point],
    options: &SimulateOptions,
) -> Result<Trajectory, SimulationError> {
    simulate_with_interruptible(scene, chain, path, options, &mut |_| false)
}

/// [`simulate_interruptible`](crate::simulate_interruptible) on `options.threads` threads: the
/// run of [`simulate_with`], asking `stop` whether to stop, `chain` left as it is.
/// [`Chain::step_along_with`] makes the same run on the chain itself.
///
/// ```
/// # use hypersnake2d::{simulate_with_interruptible, Chain, Error, Point, Scene, SimulateOptions, Vector};
/// let chain = Chain::straight(Point::origin(), -Vector::x(), 50.0, 500).unwrap();
/// let path: Vec<Point> = (1..=1000).map(|k| Point::new(0.05 * k as f64, 0.0)).collect();
/// let options = SimulateOptions { threads: 2, min_links: 0 };
/// let failure = simulate_with_interruptible(&Scene::default(), &chain, &path, &options, &mut |_| true)
///     .unwrap_err();
/// assert!(matches!(failure.error, Error::Interrupted { .. }));
/// assert_eq!(failure.error.step(), Some(failure.completed.steps() + 1));
/// assert_eq!(chain.steps_taken(), 0);
/// ```
#[allow(clippy::result_large_err)]
pub fn simulate_with_interruptible(
    scene: &Scene,
    chain: &Chain,
    path: &[Point],
    options: &SimulateOptions,
    stop: &mut dyn FnMut(usize) -> bool,
) -> Result<Trajectory, SimulationError> {
    chain.clone().step_along_with(scene, path, options, stop)
}

impl Chain {
    /// [`Chain::step_along_interruptible`] on `options.threads` threads: the run of
    /// [`simulate_with_interruptible`] made on the chain itself. While the threads work, `stop`
    /// is asked from the calling thread (which only waits for them) about every millisecond,
    /// with the link steps done since it was last asked; the steps that the wavefront makes
    /// alone (see the module) ask it as [`simulate_interruptible`](crate::simulate_interruptible)
    /// does. When it returns true the run ends with [`Error::Interrupted`] and every step
    /// completed before the first one not finished, the chain left after the last of them: a
    /// prefix of the serial run's trajectory, bit for bit.
    ///
    /// ```
    /// # use hypersnake2d::{Chain, Error, Point, Scene, SimulateOptions, Vector};
    /// let mut chain = Chain::straight(Point::origin(), -Vector::x(), 50.0, 500).unwrap();
    /// let path: Vec<Point> = (1..=1000).map(|k| Point::new(0.05 * k as f64, 0.0)).collect();
    /// let options = SimulateOptions { threads: 2, min_links: 0 };
    /// let failure = chain.step_along_with(&Scene::default(), &path, &options, &mut |_| true)
    ///     .unwrap_err();
    /// assert!(matches!(failure.error, Error::Interrupted { .. }));
    /// assert_eq!(chain.steps_taken(), failure.completed.steps());
    /// ```
    #[allow(clippy::result_large_err)]
    pub fn step_along_with(
        &mut self,
        scene: &Scene,
        path: &[Point],
        options: &SimulateOptions,
        stop: &mut dyn FnMut(usize) -> bool,
    ) -> Result<Trajectory, SimulationError> {
        check_threads(self, options)?;
        if serial(self, path, options) {
            return self.step_along_interruptible(scene, path, stop);
        }
        let trajectory = begin(scene, self, path)?;
        run_wavefront(scene, self, path, 0, options, stop, trajectory)
    }

    /// [`Chain::continue_along`] on `options.threads` threads, asking `stop` as
    /// [`Chain::step_along_with`] does: the next piece of a run under way, bit for bit the
    /// serial piece.
    ///
    /// ```
    /// # use hypersnake2d::{simulate, Chain, Point, Scene, SimulateOptions, Vector};
    /// let path: Vec<Point> = (1..=40).map(|k| Point::new(0.05 * k as f64, 0.0)).collect();
    /// let start = Chain::straight(Point::origin(), -Vector::x(), 50.0, 500).unwrap();
    /// let whole = simulate(&Scene::default(), &start, &path).unwrap();
    /// let mut chain = start.clone();
    /// let first = chain.step_along(&Scene::default(), &path[..15]).unwrap();
    /// let options = SimulateOptions { threads: 2, min_links: 0 };
    /// let rest = chain
    ///     .continue_along_with(&Scene::default(), &path[15..], 15, &options, &mut |_| false)
    ///     .unwrap();
    /// let joined = [first.positions(), &rest.positions()[501 * 2..]].concat();
    /// assert_eq!(joined, whole.positions());
    /// ```
    #[allow(clippy::result_large_err)]
    pub fn continue_along_with(
        &mut self,
        scene: &Scene,
        path: &[Point],
        done: usize,
        options: &SimulateOptions,
        stop: &mut dyn FnMut(usize) -> bool,
    ) -> Result<Trajectory, SimulationError> {
        check_threads(self, options)?;
        if serial(self, path, options) {
            return self.continue_along(scene, path, done, stop);
        }
        match Trajectory::starting_from(self, path.len(), "head path") {
            Ok(trajectory) => run_wavefront(scene, self, path, done, options, stop, trajectory),
            Err(error) => Err(SimulationError {
                error,
                completed: Trajectory::start_only(self),
            }),
        }
    }
}

#[allow(clippy::result_large_err)]
fn check_threads(chain: &Chain, options: &SimulateOptions) -> Result<(), SimulationError> {
    if options.threads == 0 {
        return Err(SimulationError {
            error: Error::InvalidSetting {
                field: "threads",
                value: 0.0,
                expected: "at least 1",
            },
            completed: Trajectory::start_only(chain),
        });
    }
    Ok(())
}

/// Whether the run is made serially: one thread, a short body or a path of one step.
fn serial(chain: &Chain, path: &[Point], options: &SimulateOptions) -> bool {
    options.threads == 1 || chain.links() < options.min_links.max(1) || path.len() < 2
}

/// The steps of a run along `path` as a wavefront, recorded into `trajectory` (the chain's
/// state, with room for the path); `done` head positions of the run came before `path[0]`.
#[allow(clippy::result_large_err)]
fn run_wavefront(
    scene: &Scene,
    chain: &mut Chain,
    path: &[Point],
    done: usize,
    options: &SimulateOptions,
    stop: &mut dyn FnMut(usize) -> bool,
    trajectory: Trajectory,
) -> Result<Trajectory, SimulationError> {
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
    {
        Ok(pool) => pool,
        // No threads to be had: the serial run is the same run.
        Err(_) => return follow_path(scene, chain, path, done, stop, trajectory),
    };
    let links = chain.links();
    let row = (links + 1) * DIM;
    let mut positions = trajectory.into_parts().0;
    positions.resize((path.len() + 1) * row, 0.0);
    let mut reports = vec![StepReport::default(); path.len()];
    let mut contacts = vec![0_u8; path.len() * links];
    // Rows 0..=made are made.
    let mut made = 0;
    let fail = |error: Error,
                made: usize,
                mut positions: Vec<Real>,
                mut reports: Vec<_>,
                mut contacts: Vec<u8>| {
        positions.truncate((made + 1) * row);
        reports.truncate(made);
        contacts.truncate(made * links);
        SimulationError {
            error: error.at_step(done.saturating_add(made + 1)),
            completed: Trajectory::from_parts(links, positions, reports, contacts),
        }
    };
    loop {
        let mut near = chain.take_near_caches();
        let ended = Wavefront {
            scene,
            chain,
            path,
            start: made,
            threads: options.threads,
        }
        .run(
            &pool,
            &mut near,
            &mut positions,
            &mut reports,
            &mut contacts,
            stop,
        );
        chain.put_near_caches(near);
        let last = ended.next - 1;
        if last > made {
            let last_contacts = &contacts[(last - 1) * links..last * links];
            chain.set_state(
                &positions[last * row..(last + 1) * row],
                Some(last_contacts),
                last - made,
            );
            made = last;
        }
        if ended.next > path.len() {
            break;
        }
        if ended.interrupted {
            let error = Error::Interrupted {
                step: chain.steps_taken() + 1,
            };
            return Err(fail(error, made, positions, reports, contacts));
        }
        match chain.step_interruptible(scene, &path[ended.next - 1], stop) {
            Ok(report) => {
                for (slot, point) in positions[ended.next * row..(ended.next + 1) * row]
                    .chunks_exact_mut(DIM)
                    .zip(chain.positions())
                {
                    slot.copy_from_slice(point.coords.as_slice());
                }
                contacts[(ended.next - 1) * links..ended.next * links]
                    .copy_from_slice(chain.link_contacts());
                reports[ended.next - 1] = report;
                made = ended.next;
            }
            Err(error) => return Err(fail(error, made, positions, reports, contacts)),
        }
    }
    Ok(Trajectory::from_parts(links, positions, reports, contacts))
}

/// How one run of the wavefront ended: the first row it did not make (`path.len() + 1` when
/// it made them all), and whether `stop` asked it to end.
struct Ended {
    next: usize,
    interrupted: bool,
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

/// A row being made: what it writes of the trajectory (its joints, flat; its links' contacts;
/// its report), and where its walk along the links stands between two blocks.
struct RowWork<'a> {
    joints: &'a mut [Real],
    contacts: &'a mut [u8],
    report_slot: &'a mut StepReport,
    next_block: usize,
    anchor: Point,
    anchor_front: Point,
    front_old: Point,
    anchor_moved_squared: Real,
    report: StepReport,
}

/// How a block of links ended.
enum Block {
    Done,
    /// The serial run would split its step or fail in it: the wavefront stops before it.
    Stop,
    /// `stop` said to stop: the block was left part-way.
    Interrupted,
}

/// A lock that a panic elsewhere has not made unusable (the panic itself reaches the caller).
fn lock<T>(mutex: &Mutex<T>) -> MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(PoisonError::into_inner)
}

impl Wavefront<'_> {
    /// Makes rows `start + 1 ..` on the pool's threads until the path ends, a row must be
    /// made serially or `stop` (asked on this thread while the others work) says to stop;
    /// returns the first row not made (`path.len() + 1` when none). Every row before it is
    /// written to `positions`, `reports` and `contacts`; the caches `near` are the chain's.
    ///
    /// The work is blocks of links: block `b` of row `r` is ready once block `b - 1` of row
    /// `r` and block `b` of row `r - 1` are done, and any thread takes the lowest ready one,
    /// so that a thread the system holds back delays only the block it holds.
    fn run(
        &self,
        pool: &rayon::ThreadPool,
        near: &mut [NearCache],
        positions: &mut [Real],
        reports: &mut [StepReport],
        contacts: &mut [u8],
        stop: &mut dyn FnMut(usize) -> bool,
    ) -> Ended {
        let links = self.chain.links();
        let row = (links + 1) * DIM;
        // About 16 blocks a row: a step follows close behind the one before, and the threads
        // meet rarely.
        let block = (links / 16).clamp(8, 4096);
        let blocks = links.div_ceil(block);
        // Rows in flight lie within `window` steps after the last row made, each reading the
        // row before: `window + 2` slots keep the last row made (where a serial step starts)
        // intact. Several rows a thread: where the system holds a thread back mid-block, the
        // others still find blocks of later rows to make.
        let window = ROWS_PER_THREAD * self.threads;
        let slots = window + 2;
        let start = self.start;
        let ring: Vec<Vec<Mutex<Vec<Point>>>> = (0..slots)
            .map(|slot| {
                (0..blocks)
                    .map(|b| {
                        let followers = &self.chain.positions()[1 + b * block..];
                        let count = block.min(links - b * block);
                        Mutex::new(if slot == start % slots {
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
        let progress: Vec<AtomicU64> = (0..slots)
            .map(|slot| {
                AtomicU64::new(if slot == start % slots {
                    start as u64 * per_row + blocks as u64
                } else {
                    0
                })
            })
            .collect();
        let caches: Vec<Mutex<&mut [NearCache]>> = near.chunks_mut(block).map(Mutex::new).collect();
        let rows: Vec<Mutex<RowWork<'_>>> = positions[(start + 1) * row..]
            .chunks_exact_mut(row)
            .zip(contacts[start * links..].chunks_exact_mut(links))
            .zip(reports[start..].iter_mut())
            .map(|((joints, contacts), report_slot)| {
                Mutex::new(RowWork {
                    joints,
                    contacts,
                    report_slot,
                    next_block: 0,
                    anchor: Point::origin(),
                    anchor_front: Point::origin(),
                    front_old: Point::origin(),
                    anchor_moved_squared: 0.0,
                    report: StepReport::default(),
                })
            })
            .collect();
        let shared = Shared {
            ring: &ring,
            progress: &progress,
            stop: AtomicUsize::new(usize::MAX),
            made: AtomicUsize::new(start),
            rows: &rows,
            caches: &caches,
            rule: self.chain.link_rule(),
            guard: Guard::new(
                self.scene,
                self.chain.solver().settings(),
                self.chain.max_substeps() > 1,
            ),
            block,
            blocks,
            per_row,
            window,
            signal: Signal::default(),
            interrupted: AtomicBool::new(false),
            link_steps: AtomicUsize::new(0),
            finished: Finished::default(),
        };
        let interrupted = std::thread::scope(|scope| {
            let workers = scope.spawn(|| {
                pool.broadcast(|_| {
                    Worker {
                        wavefront: self,
                        shared: &shared,
                        solver: self.chain.solver().clone(),
                        sweep_near: Vec::with_capacity(16),
                    }
                    .work()
                });
                shared.finished.set();
            });
            // This thread only asks `stop`: a caller's stop check may need to be asked from
            // its own thread (Python's signal handlers run on the main thread only).
            let mut interrupted = false;
            while !shared.finished.wait(POLL_INTERVAL) && !workers.is_finished() {
                if !interrupted && stop(shared.link_steps.swap(0, Ordering::Relaxed)) {
                    interrupted = true;
                    shared.interrupted.store(true, Ordering::SeqCst);
                    shared.signal.notify();
                }
            }
            if let Err(panic) = workers.join() {
                std::panic::resume_unwind(panic);
            }
            interrupted
        });
        let next = shared.stop.load(Ordering::SeqCst).min(self.path.len() + 1);
        if interrupted {
            // Every row up to the last made is whole: the run ends after it.
            let made = shared.made.load(Ordering::SeqCst);
            Ended {
                next: next.min(made + 1),
                interrupted: made < self.path.len(),
            }
        } else {
            Ended {
                next,
                interrupted: false,
            }
        }
    }
}

/// What the threads of one run share.
struct Shared<'a, 'b> {
    ring: &'a [Vec<Mutex<Vec<Point>>>],
    progress: &'a [AtomicU64],
    // The first row that must be made serially (usize::MAX: none so far).
    stop: AtomicUsize,
    // The last row made: every row up to it is.
    made: AtomicUsize,
    rows: &'a [Mutex<RowWork<'b>>],
    caches: &'a [Mutex<&'b mut [NearCache]>],
    rule: LinkRule<'a>,
    guard: Guard,
    block: usize,
    blocks: usize,
    per_row: u64,
    window: usize,
    signal: Signal,
    // Set when `stop` said to stop: the threads leave their blocks and return.
    interrupted: AtomicBool,
    // Link steps done since `stop` was last asked.
    link_steps: AtomicUsize,
    // Set when every thread has returned.
    finished: Finished,
}

/// One thread of a run.
struct Worker<'a, 'b, 'c> {
    wavefront: &'a Wavefront<'a>,
    shared: &'a Shared<'b, 'c>,
    solver: crate::link_step::LinkStepSolver,
    sweep_near: Vec<u32>,
}

impl Worker<'_, '_, '_> {
    /// Takes the lowest ready block, again and again, until every row before the stop (or
    /// the path's end) is made.
    fn work(&mut self) {
        let shared = self.shared;
        // Should a block panic (a bug), the others must not wait for its row for ever: the
        // run stops, and the panic reaches the caller.
        let _stop_on_panic = StopOnPanic(&shared.stop);
        let (start, steps, window) = (
            self.wavefront.start,
            self.wavefront.path.len(),
            shared.window,
        );
        loop {
            if shared.interrupted.load(Ordering::SeqCst) {
                return;
            }
            let seen = shared.signal.generation();
            let made = shared.made.load(Ordering::SeqCst);
            let stop = shared.stop.load(Ordering::SeqCst);
            let last = (made + window).min(steps).min(stop.saturating_sub(1));
            if made >= last {
                if made >= steps || made + 1 >= stop {
                    return;
                }
                shared.signal.wait(seen);
                continue;
            }
            let mut worked = false;
            for r in made + 1..=last {
                let Ok(mut work) = shared.rows[r - start - 1].try_lock() else {
                    continue;
                };
                let b = work.next_block;
                if b == shared.blocks || !self.ready(r - 1, b) {
                    continue;
                }
                match self.block(r, b, &mut work) {
                    Block::Done => {
                        work.next_block = b + 1;
                        shared.progress[r % shared.ring.len()]
                            .store(r as u64 * shared.per_row + b as u64 + 1, Ordering::SeqCst);
                        if b + 1 == shared.blocks {
                            *work.report_slot = work.report;
                            // Row r - 1 is made (its last block came before this one).
                            shared.made.fetch_max(r, Ordering::SeqCst);
                        }
                    }
                    Block::Stop => {
                        shared.stop.fetch_min(r, Ordering::SeqCst);
                    }
                    // The run ends: the row is not made.
                    Block::Interrupted => {}
                }
                drop(work);
                shared.signal.notify();
                worked = true;
                break;
            }
            if !worked {
                shared.signal.wait(seen);
            }
        }
    }

    /// Whether block `b` of row `r` is done (always, for the row the run starts from).
    fn ready(&self, r: usize, b: usize) -> bool {
        let shared = self.shared;
        r == self.wavefront.start
            || shared.progress[r % shared.ring.len()].load(Ordering::SeqCst)
                > r as u64 * shared.per_row + b as u64
    }

    /// Block `b` of row `r` (the state after step `r` of the path), its links as unsplit link
    /// steps, or why not.
    fn block(&mut self, r: usize, b: usize, work: &mut RowWork<'_>) -> Block {
        let Wavefront {
            scene,
            chain,
            path,
            start,
            ..
        } = *self.wavefront;
        let shared = self.shared;
        if b == 0 {
            let step = chain.steps_taken() + (r - start);
            let head = path[r - 1];
            let head_old = if r - 1 == start {
                chain.positions()[0]
            } else {
                path[r - 2]
            };
            if chain.check_head(scene, &head, &head_old, step).is_err() {
                return Block::Stop;
            }
            work.joints[..DIM].copy_from_slice(head.coords.as_slice());
            work.anchor = head;
            work.anchor_front = head;
            work.front_old = head_old;
            work.anchor_moved_squared = (head - head_old).norm_squared();
            work.report = StepReport {
                min_clearance: Real::INFINITY,
                substeps: 1,
                ..StepReport::default()
            };
        }
        let slots = shared.ring.len();
        let old_block = lock(&shared.ring[(r - 1) % slots][b]);
        let mut new_block = lock(&shared.ring[r % slots][b]);
        let mut caches = lock(&shared.caches[b]);
        let RowWork {
            joints,
            contacts,
            anchor,
            anchor_front,
            front_old,
            anchor_moved_squared,
            report,
            ..
        } = work;
        for (i, old_position) in old_block.iter().enumerate() {
            // As often as a serial step asks its stop check.
            if i % 64 == 63 && shared.interrupted.load(Ordering::Relaxed) {
                return Block::Interrupted;
            }
            let link = b * shared.block + i;
            let outcome = shared.rule.solve(
                &mut self.solver,
                &mut caches[i],
                report.min_clearance,
                scene,
                link,
                front_old,
                old_position,
                anchor,
                anchor_front,
            );
            match outcome.status {
                LinkStepStatus::Infeasible | LinkStepStatus::Unconverged => return Block::Stop,
                LinkStepStatus::Fallback => report.fallbacks += 1,
                LinkStepStatus::Free | LinkStepStatus::Contact => {}
            }
            let moved_squared = (outcome.position - old_position).norm_squared();
            if shared
                .guard
                .may_matter(*anchor_moved_squared, moved_squared)
                && shared
                    .guard
                    .certify(
                        scene,
                        [*front_old, *old_position],
                        [*anchor, outcome.position],
                        &caches[i],
                        &mut self.sweep_near,
                    )
                    .is_some()
            {
                // The serial step splits here (a first level of splitting always may).
                return Block::Stop;
            }
            new_block[i] = outcome.position;
            joints[(link + 1) * DIM..(link + 2) * DIM]
                .copy_from_slice(outcome.position.coords.as_slice());
            contacts[link] = contact_count(&outcome);
            report.add_link(&outcome);
            *anchor_moved_squared = moved_squared;
            *front_old = *old_position;
            *anchor_front = *anchor;
            *anchor = outcome.position;
        }
        shared
            .link_steps
            .fetch_add(old_block.len(), Ordering::Relaxed);
        Block::Done
    }
}

/// Stops a run when dropped by a panic.
struct StopOnPanic<'a>(&'a AtomicUsize);

impl Drop for StopOnPanic<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            self.0.store(0, Ordering::SeqCst);
        }
    }
}

/// How often the calling thread asks `stop` while the threads work.
const POLL_INTERVAL: Duration = Duration::from_millis(1);

/// That every thread of a run has returned, and the means to wait for it.
#[derive(Default)]
struct Finished {
    done: Mutex<bool>,
    moved: Condvar,
}

impl Finished {
    fn set(&self) {
        *lock(&self.done) = true;
        self.moved.notify_all();
    }

    /// Whether the threads have returned, waiting at most `timeout` for them.
    fn wait(&self, timeout: Duration) -> bool {
        let done = lock(&self.done);
        if *done {
            return true;
        }
        let (done, _) = self
            .moved
            .wait_timeout(done, timeout)
            .unwrap_or_else(PoisonError::into_inner);
        *done
    }
}

/// Rows in flight per thread (see [`Wavefront::run`]).
const ROWS_PER_THREAD: usize = 4;

/// Spins of a thread that found no ready block, before it sleeps.
const SPINS: u32 = 500;

/// Tells waiting threads that a block is done (or the run stops): a count of such events, and
/// the means to sleep until it moves.
#[derive(Default)]
struct Signal {
    generation: AtomicU64,
    sleepers: AtomicUsize,
    lock: Mutex<()>,
    moved: Condvar,
}

impl Signal {
    fn generation(&self) -> u64 {
        self.generation.load(Ordering::SeqCst)
    }

    fn notify(&self) {
        // Sequentially consistent with `wait`'s count and read: either the sleeper sees the
        // new generation, or this sees the sleeper.
        self.generation.fetch_add(1, Ordering::SeqCst);
        if self.sleepers.load(Ordering::SeqCst) > 0 {
            let _held = lock(&self.lock);
            self.moved.notify_all();
        }
    }

    /// Waits until the generation is no longer `seen`: spins a little (a block is usually
    /// soon done), then sleeps, so that a thread waiting for one that the system has put
    /// aside does not take its core.
    fn wait(&self, seen: u64) {
        for _ in 0..SPINS {
            if self.generation() != seen {
                return;
            }
            std::hint::spin_loop();
        }
        self.sleepers.fetch_add(1, Ordering::SeqCst);
        let mut held = lock(&self.lock);
        while self.generation() == seen {
            // A bounded sleep: woken by `notify`, or back to look in any case.
            let (next, timeout) = self
                .moved
                .wait_timeout(held, Duration::from_millis(1))
                .unwrap_or_else(PoisonError::into_inner);
            held = next;
            if timeout.timed_out() {
                break;
            }
        }
        drop(held);
        self.sleepers.fetch_sub(1, Ordering::SeqCst);
    }
}
