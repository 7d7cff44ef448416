//! Stopping work on request: a [`Token`] that an interrupt (Ctrl-C in Python, a server's time
//! limit) sets, and [`check`], which the long loops call — the segment march every
//! [`MARCH_CHECK_EVERY`] segments, every continuous march, the ascent path per sample, the FE
//! check per load step, the sweeps per diameter, the envelope per wind speed, the robust search
//! per round, a batch per row.
//!
//! The token of the work in hand is the calling thread's ([`scope`]): the model's functions keep
//! their signatures (a cancel argument would thread through every physics call for one flag),
//! and a driver that hands work to rayon's pool carries the token into each task ([`current`],
//! [`within`]), so that a cancelled request stops on every thread it uses. With no token in
//! scope [`check`] always passes: the CLI runs unchanged.

use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use crate::error::{Error, Result};

/// Segments the march takes between two checks (a check costs a few nanoseconds; 4,096
/// segments about 40 µs).
pub const MARCH_CHECK_EVERY: usize = 4096;

/// A flag shared by whoever may cancel the work and the work itself.
#[derive(Debug, Clone, Default)]
pub struct Token(Arc<AtomicBool>);

impl Token {
    /// A token not yet cancelled.
    pub fn new() -> Self {
        Self::default()
    }

    /// Ask the work to stop: every [`check`] under this token fails from now on.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether [`Token::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

thread_local! {
    static CURRENT: RefCell<Option<Token>> = const { RefCell::new(None) };
}

/// Run `work` with `token` as this thread's token (the previous one is restored after).
pub fn scope<R>(token: &Token, work: impl FnOnce() -> R) -> R {
    within(Some(token), work)
}

/// Run `work` with `token` (or none) as this thread's token: what a rayon task of a driver
/// calls with the [`current`] token of the thread that spawned it.
pub fn within<R>(token: Option<&Token>, work: impl FnOnce() -> R) -> R {
    struct Restore(Option<Token>);
    impl Drop for Restore {
        fn drop(&mut self) {
            let previous = self.0.take();
            CURRENT.with(|c| *c.borrow_mut() = previous);
        }
    }
    let previous = CURRENT.with(|c| c.replace(token.cloned()));
    let _restore = Restore(previous);
    work()
}

/// `f` with this thread's token carried into every call, wherever it runs: the closure a driver
/// gives rayon (`par_iter().map(cancel::carry(|x| …))`).
pub fn carry<T, R>(f: impl Fn(T) -> R + Sync + Send) -> impl Fn(T) -> R + Sync + Send {
    let token = current();
    move |x| within(token.as_ref(), || f(x))
}

/// This thread's token, if any.
pub fn current() -> Option<Token> {
    CURRENT.with(|c| c.borrow().clone())
}

/// Whether this thread's token has been cancelled.
pub fn requested() -> bool {
    CURRENT.with(|c| c.borrow().as_ref().is_some_and(Token::is_cancelled))
}

/// [`Error::Cancelled`] once this thread's token is cancelled.
///
/// # Errors
/// [`Error::Cancelled`] when the work was asked to stop.
#[inline]
pub fn check() -> Result<()> {
    if requested() {
        Err(Error::Cancelled("the work was stopped on request".into()))
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_check_fails_only_inside_a_cancelled_scope_and_the_scope_ends_with_its_closure() {
        assert!(check().is_ok(), "no token: always passes");
        let token = Token::new();
        scope(&token, || {
            assert!(check().is_ok());
            token.cancel();
            assert!(matches!(check(), Err(Error::Cancelled(_))));
            // a nested scope with another token, then back
            let other = Token::new();
            scope(&other, || assert!(check().is_ok()));
            assert!(check().is_err());
        });
        assert!(check().is_ok(), "the token is gone after its scope");
    }

    #[test]
    fn a_task_on_another_thread_sees_the_token_it_is_given() {
        let token = Token::new();
        token.cancel();
        let seen = scope(&token, || {
            let carried = current();
            std::thread::spawn(move || {
                let bare = check().is_err();
                let carried = within(carried.as_ref(), || check().is_err());
                (bare, carried)
            })
            .join()
            .unwrap()
        });
        assert_eq!(seen, (false, true));
    }
}
