//! [`Helper`]: a second thread that one network's work can be handed to for the length of
//! a call, the caller doing other work meanwhile (the critics' passes side by side, the
//! actor's two samples, the two products of a layer's backward pass).
//!
//! Spawning a thread per call costs about 80 microseconds on the 2-core machine of
//! BENCHMARKS.md, a fifth of a critic's pass, and waking a parked thread about 9 each
//! way (and far more under a hypervisor: on the KVM guest of 2026-12-21 an update with two
//! threads that let the helper park between its jobs took 3.7 ms against 2.1 ms on one).
//! So the helper stands, and after each job it spins for a while (`SPIN`) before parking;
//! while the caller [holds](Helper::hold) it (for the length of one gradient update,
//! whose jobs come at most a few hundred microseconds apart) either side spins up to 3 ms
//! (`HELD_SPIN`), yielding its core now and then, so that on a machine with more threads
//! than cores the thread it waits for can run. The caller spins the same way while it
//! waits for the helper's result.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::{JoinHandle, Thread};
use std::time::{Duration, Instant};

/// A job posted to the helper: a closure on the caller's stack, called once.
struct Job(*mut (dyn FnMut() + Send + 'static));

// SAFETY: the closure behind the pointer is `Send`; the caller that posts it keeps it alive
// and leaves it alone until the helper reports the job's end (see `Helper::join`).
unsafe impl Send for Job {}

/// How long either side spins before it parks.
const SPIN: Duration = Duration::from_micros(300);

/// How long either side spins before it parks while the helper is held (the jobs of one
/// update come well within this). Past it the waiting side parks as usual: a wait that
/// long means the other thread has no core (more threads than cores on the machine).
const HELD_SPIN: Duration = Duration::from_millis(3);

const IDLE: u32 = 0;
const POSTED: u32 = 1;
const DONE: u32 = 2;
const PANICKED: u32 = 3;
const SHUTDOWN: u32 = 4;

struct Shared {
    state: AtomicU32,
    /// While set (a [`Hold`] lives), either side spins longer before it parks
    /// (`HELD_SPIN`): more jobs are coming soon.
    held: AtomicBool,
    job: Mutex<Option<Job>>,
    /// The thread waiting for the job's end.
    caller: Mutex<Option<Thread>>,
}

/// Spins (then parks) until `state` is one of `until`; returns it. While `held` the spin
/// lasts longer ([`HELD_SPIN`]) and yields the core now and then, so that a thread it
/// waits for that shares its core (an oversubscribed machine) gets to run.
fn wait_for(state: &AtomicU32, held: &AtomicBool, until: &[u32]) -> u32 {
    let start = Instant::now();
    let mut spins = 0u32;
    loop {
        let s = state.load(Ordering::Acquire);
        if until.contains(&s) {
            return s;
        }
        spins = spins.wrapping_add(1);
        if !spins.is_multiple_of(64) {
            std::hint::spin_loop();
            continue;
        }
        let is_held = held.load(Ordering::Relaxed);
        let limit = if is_held { HELD_SPIN } else { SPIN };
        if start.elapsed() < limit {
            if is_held && spins.is_multiple_of(1024) {
                std::thread::yield_now();
            } else {
                std::hint::spin_loop();
            }
        } else {
            // Woken by the other side's `unpark`, which comes after its store of the
            // state (a wake-up before the park is kept by the thread's token); the timeout
            // only bounds what an unforeseen missed wake-up would cost, and keeps an idle
            // helper's polling to 20 times a second.
            std::thread::park_timeout(Duration::from_millis(50));
        }
    }
}

/// A standing worker thread. See the [module docs](self).
pub(crate) struct Helper {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
}

impl Helper {
    /// Starts the thread; `None` if the system refuses one (the work then stays on the
    /// caller's thread).
    pub fn new() -> Option<Self> {
        let shared = Arc::new(Shared {
            state: AtomicU32::new(IDLE),
            held: AtomicBool::new(false),
            job: Mutex::new(None),
            caller: Mutex::new(None),
        });
        let s = shared.clone();
        let thread = std::thread::Builder::new()
            .name("rlpath-helper".into())
            .spawn(move || loop {
                if wait_for(&s.state, &s.held, &[POSTED, SHUTDOWN]) == SHUTDOWN {
                    return;
                }
                let job = s.job.lock().unwrap_or_else(PoisonError::into_inner).take();
                // SAFETY: the closure lives until this job's end is stored below (`Job`).
                let ok = job.is_some_and(|Job(f)| {
                    catch_unwind(AssertUnwindSafe(|| unsafe { (*f)() })).is_ok()
                });
                s.state
                    .store(if ok { DONE } else { PANICKED }, Ordering::Release);
                if let Some(t) = s
                    .caller
                    .lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .as_ref()
                {
                    t.unpark();
                }
            })
            .ok()?;
        Some(Self {
            shared,
            thread: Some(thread),
        })
    }

    /// Runs `here` on this thread and `there` on the helper, side by side, and returns
    /// both results once both are done. A panic in either is raised here, after both
    /// have finished.
    pub fn join<A, B, RA, RB>(&self, here: A, there: B) -> (RA, RB)
    where
        A: FnOnce() -> RA,
        B: FnOnce() -> RB + Send,
        RB: Send,
    {
        let mut slot: Option<RB> = None;
        let mut there = Some(there);
        let out = &mut slot;
        // On this frame, not boxed: posting a job allocates nothing.
        let mut call = move || {
            if let Some(f) = there.take() {
                *out = Some(f());
            }
        };
        let ptr: *mut (dyn FnMut() + Send + '_) = &mut call;
        // SAFETY: the job borrows from this frame (`call`, `slot` and what `there`
        // captures). Only the helper runs it, and it sets the state to DONE or PANICKED
        // when the job has finished; `Wait` below waits for that before this function
        // returns or unwinds, so every borrow outlives the job's run.
        let job = Job(unsafe {
            std::mem::transmute::<*mut (dyn FnMut() + Send + '_), *mut (dyn FnMut() + Send + 'static)>(
                ptr,
            )
        });
        let sh = &*self.shared;
        *sh.caller.lock().unwrap_or_else(PoisonError::into_inner) = Some(std::thread::current());
        *sh.job.lock().unwrap_or_else(PoisonError::into_inner) = Some(job);
        sh.state.store(POSTED, Ordering::Release);
        if let Some(t) = &self.thread {
            t.thread().unpark();
        }
        /// Waits for the helper's end of the job when dropped (on the way out of a panic in
        /// `here` too); `ok` says whether it finished without panicking.
        struct Wait<'a> {
            state: &'a AtomicU32,
            held: &'a AtomicBool,
            ok: Option<bool>,
        }
        impl Wait<'_> {
            fn finish(&mut self) -> bool {
                *self.ok.get_or_insert_with(|| {
                    let s = wait_for(self.state, self.held, &[DONE, PANICKED]);
                    self.state.store(IDLE, Ordering::Release);
                    s == DONE
                })
            }
        }
        impl Drop for Wait<'_> {
            fn drop(&mut self) {
                self.finish();
            }
        }
        let mut wait = Wait {
            state: &sh.state,
            held: &sh.held,
            ok: None,
        };
        let a = here();
        let ok = wait.finish();
        drop(wait);
        match (ok, slot) {
            (true, Some(b)) => (a, b),
            _ => panic!("a network pass on the helper thread panicked"),
        }
    }
}

/// Work below this many multiply-adds stays on one thread: handing it over (about a
/// microsecond there and back) would cost about what it saves. A layer of a `[256, 128]`
/// batch into 128 units is 4.2 M, its 1-wide head 32 K; the networks of the tests' tiny
/// configurations (hidden 8) stay below it.
pub(crate) const WORTH_SHARING: usize = 1 << 15;

/// Runs `here` and `there`: side by side on `helper` when there is one, else `there`
/// first and then `here` on this thread.
pub(crate) fn join(
    helper: Option<&Helper>,
    mut here: impl FnMut(),
    mut there: impl FnMut() + Send,
) {
    match helper {
        Some(h) => {
            h.join(here, there);
        }
        None => {
            there();
            here();
        }
    }
}

/// Keeps both sides of a [`Helper`] spinning longer before they park while it lives
/// ([`Helper::hold`]). It shares the helper's state rather than borrowing the helper, so
/// that the agent that owns the helper can be borrowed mutably meanwhile.
pub(crate) struct Hold(Arc<Shared>);

impl Drop for Hold {
    fn drop(&mut self) {
        self.0.held.store(false, Ordering::Relaxed);
    }
}

impl Helper {
    /// Until the returned guard is dropped, either side spins longer before it parks
    /// (`HELD_SPIN`): for a burst of jobs (one gradient update). Spinning keeps the
    /// helper's core busy, so hold only while work is coming.
    pub fn hold(&self) -> Hold {
        self.shared.held.store(true, Ordering::Relaxed);
        Hold(self.shared.clone())
    }
}

impl Drop for Helper {
    fn drop(&mut self) {
        self.shared.state.store(SHUTDOWN, Ordering::Release);
        if let Some(t) = self.thread.take() {
            t.thread().unpark();
            let _ = t.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_sides_run_and_borrow_from_the_caller() {
        let h = Helper::new().expect("a thread");
        let mut left = vec![1, 2, 3];
        let mut right = vec![10i64, 20];
        for k in 1..=100 {
            let (a, b) = h.join(
                || {
                    left.iter_mut().for_each(|v| *v += 1);
                    left.len()
                },
                || {
                    right.iter_mut().for_each(|v| *v += 3);
                    right.iter().sum::<i64>()
                },
            );
            assert_eq!((a, b), (3, 30 + 6 * k));
            if k % 25 == 0 {
                // Long enough for the helper to park: it is woken again.
                std::thread::sleep(Duration::from_millis(3));
            }
        }
        assert_eq!(left, [101, 102, 103]);
        assert_eq!(right, [310, 320]);
    }

    #[test]
    fn a_hold_keeps_jobs_running_and_ends_with_its_guard() {
        let h = Helper::new().expect("a thread");
        let hold = h.hold();
        assert!(h.shared.held.load(Ordering::Relaxed));
        for k in 0..20 {
            if k % 5 == 0 {
                // Longer than SPIN: jobs still run across such gaps (whether the helper
                // spun or parked meanwhile is timing, measured by benches/update_threads.rs).
                std::thread::sleep(Duration::from_millis(1));
            }
            assert_eq!(h.join(|| k, || k + 1), (k, k + 1));
        }
        drop(hold);
        assert!(!h.shared.held.load(Ordering::Relaxed));
        std::thread::sleep(Duration::from_millis(2));
        assert_eq!(h.join(|| 1, || 2), (1, 2));
        let mut order = Vec::new();
        let mut there = 0;
        join(None, || order.push("here"), || there += 1);
        assert_eq!((order, there), (vec!["here"], 1));
    }

    #[test]
    fn a_panic_on_either_side_is_raised_on_the_caller_and_the_helper_goes_on() {
        let h = Helper::new().expect("a thread");
        let r = catch_unwind(AssertUnwindSafe(|| {
            h.join(|| 1, || -> i32 { panic!("boom") })
        }));
        assert!(r.is_err());
        assert_eq!(h.join(|| 1, || 2), (1, 2));
        let mut touched = false;
        let r = catch_unwind(AssertUnwindSafe(|| {
            h.join(|| -> i32 { panic!("here") }, || touched = true)
        }));
        assert!(r.is_err());
        assert!(
            touched,
            "the helper's side ran to its end before the unwinding went on"
        );
        assert_eq!(h.join(|| 3, || 4), (3, 4));
    }
}
