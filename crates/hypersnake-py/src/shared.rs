//! One mutable object used from several Python threads: a chain or an arm that one thread
//! steps without the GIL while others read it. [`Shared`] serialises them: a step takes the
//! value out for the time it runs, and whoever needs it meanwhile waits (without the GIL) until
//! it is put back, so that reads see the chain before or after a step, never a `RuntimeError:
//! Already borrowed`. The same thread asking for a value it has out (a signal handler or a
//! callback running inside its own step) gets an `InvalidInputError` instead of a deadlock.

use std::sync::{Condvar, Mutex, MutexGuard};
use std::thread::ThreadId;

use pyo3::prelude::*;

use crate::errors::invalid;

enum Slot<T> {
    Here(T),
    Out(ThreadId),
}

pub struct Shared<T> {
    slot: Mutex<Slot<T>>,
    returned: Condvar,
}

/// The value taken out of a [`Shared`] for a long piece of work; put back when dropped (also
/// when the work panics).
pub struct Taken<'a, T> {
    home: &'a Shared<T>,
    value: Option<T>,
}

impl<T> std::ops::Deref for Taken<'_, T> {
    type Target = T;
    fn deref(&self) -> &T {
        self.value
            .as_ref()
            .expect("a taken value is here until dropped")
    }
}

impl<T> std::ops::DerefMut for Taken<'_, T> {
    fn deref_mut(&mut self) -> &mut T {
        self.value
            .as_mut()
            .expect("a taken value is here until dropped")
    }
}

impl<T> Drop for Taken<'_, T> {
    fn drop(&mut self) {
        if let Some(value) = self.value.take() {
            *self.home.lock() = Slot::Here(value);
            self.home.returned.notify_all();
        }
    }
}

impl<T> Shared<T> {
    fn lock(&self) -> MutexGuard<'_, Slot<T>> {
        // Nothing panics while holding the lock: a poisoned one still holds a whole value.
        self.slot
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

impl<T: Send> Shared<T> {
    pub fn new(value: T) -> Self {
        Self {
            slot: Mutex::new(Slot::Here(value)),
            returned: Condvar::new(),
        }
    }

    /// Waits (without the GIL) until the value is here; an error if this very thread has it
    /// out.
    fn wait_here(&self, py: Python<'_>, name: &str) -> PyResult<MutexGuard<'_, Slot<T>>> {
        let me = std::thread::current().id();
        loop {
            let guard = self.lock();
            match &*guard {
                Slot::Here(_) => return Ok(guard),
                Slot::Out(owner) if *owner == me => {
                    return Err(invalid(
                        py,
                        format!("{name}: is in use by a step or reach running in this same thread (a signal handler or callback cannot use it meanwhile)"),
                    ))
                }
                Slot::Out(_) => {
                    drop(guard);
                    py.detach(|| {
                        let guard = self.lock();
                        let _unused = self
                            .returned
                            .wait_while(guard, |slot| matches!(slot, Slot::Out(_)))
                            .unwrap_or_else(|poisoned| poisoned.into_inner());
                    });
                }
            }
        }
    }

    /// Runs `read` on the value, once no other thread has it out.
    pub fn read<R>(&self, py: Python<'_>, name: &str, read: impl FnOnce(&T) -> R) -> PyResult<R> {
        let guard = self.wait_here(py, name)?;
        match &*guard {
            Slot::Here(value) => Ok(read(value)),
            Slot::Out(_) => unreachable!("wait_here returns with the value here"),
        }
    }

    /// Takes the value out for work without the GIL (others wait for it meanwhile).
    pub fn take(&self, py: Python<'_>, name: &str) -> PyResult<Taken<'_, T>> {
        let mut guard = self.wait_here(py, name)?;
        let slot = std::mem::replace(&mut *guard, Slot::Out(std::thread::current().id()));
        match slot {
            Slot::Here(value) => Ok(Taken {
                home: self,
                value: Some(value),
            }),
            Slot::Out(_) => unreachable!("wait_here returns with the value here"),
        }
    }
}
