//! What bounds the server's connections and its work: the connection slots, where a client that
//! is still sending its request gives way to a new one once every slot is taken (so that slow
//! heads can hold the slots only until someone else needs them), and the workers, handed out
//! in order of arrival.

use std::collections::VecDeque;
use std::net::{Shutdown, TcpStream};
use std::sync::{Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// The open connections, at most `max`.
pub(super) struct Slots {
    table: Mutex<Table>,
    max: usize,
}

struct Table {
    next: u64,
    open: Vec<Slot>,
}

struct Slot {
    id: u64,
    opened: Instant,
    /// Still sending its request (or being drained after its answer): it may be let go.
    reading: bool,
    /// A handle on the socket, to shut it down.
    stream: TcpStream,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl Slots {
    pub(super) fn new(max: usize) -> Self {
        Self {
            table: Mutex::new(Table {
                next: 0,
                open: Vec::new(),
            }),
            max,
        }
    }

    /// A slot for `stream`: a free one, or the one of the connection that has been sending
    /// its request the longest (shut down). None when every slot holds a request being
    /// answered.
    pub(super) fn admit(&self, stream: &TcpStream) -> Option<u64> {
        let handle = stream.try_clone().ok()?;
        let mut t = lock(&self.table);
        if t.open.len() >= self.max {
            let oldest = t
                .open
                .iter()
                .enumerate()
                .filter(|(_, s)| s.reading)
                .min_by_key(|(_, s)| s.opened)
                .map(|(k, _)| k)?;
            let gone = t.open.swap_remove(oldest);
            gone.stream.shutdown(Shutdown::Both).ok();
        }
        let id = t.next;
        t.next += 1;
        t.open.push(Slot {
            id,
            opened: Instant::now(),
            reading: true,
            stream: handle,
        });
        Some(id)
    }

    /// Mark slot `id` as sending (true) or as a request being answered (false).
    pub(super) fn set_reading(&self, id: u64, reading: bool) {
        if let Some(s) = lock(&self.table).open.iter_mut().find(|s| s.id == id) {
            s.reading = reading;
        }
    }

    /// Free slot `id` (its connection is done).
    pub(super) fn leave(&self, id: u64) {
        lock(&self.table).open.retain(|s| s.id != id);
    }

    /// Shut down every connection still sending its request (the server is stopping).
    pub(super) fn shut_readers(&self) {
        let mut t = lock(&self.table);
        for s in t.open.iter().filter(|s| s.reading) {
            s.stream.shutdown(Shutdown::Both).ok();
        }
        t.open.retain(|s| !s.reading);
    }

    /// Whether no connection is open, waiting up to `limit` for it.
    pub(super) fn wait_empty(&self, limit: Duration) -> bool {
        let until = Instant::now() + limit;
        loop {
            if lock(&self.table).open.is_empty() {
                return true;
            }
            if Instant::now() >= until {
                return false;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}

/// The workers: at most `n` requests compute at once, the others wait in order of arrival.
pub(super) struct Workers {
    queue: Mutex<Queue>,
    changed: Condvar,
}

struct Queue {
    free: usize,
    next: u64,
    waiting: VecDeque<u64>,
}

impl Workers {
    pub(super) fn new(n: usize) -> Self {
        Self {
            queue: Mutex::new(Queue {
                free: n,
                next: 0,
                waiting: VecDeque::new(),
            }),
            changed: Condvar::new(),
        }
    }

    /// A worker before `deadline`, after every request that asked earlier; false if none came
    /// free in time.
    pub(super) fn acquire_before(&self, deadline: Instant) -> bool {
        let mut q = lock(&self.queue);
        let ticket = q.next;
        q.next += 1;
        q.waiting.push_back(ticket);
        loop {
            if q.free > 0 && q.waiting.front() == Some(&ticket) {
                q.waiting.pop_front();
                q.free -= 1;
                self.changed.notify_all();
                return true;
            }
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                q.waiting.retain(|&t| t != ticket);
                self.changed.notify_all();
                return false;
            }
            q = self
                .changed
                .wait_timeout(q, left)
                .unwrap_or_else(|e| e.into_inner())
                .0;
        }
    }

    pub(super) fn release(&self) {
        lock(&self.queue).free += 1;
        self.changed.notify_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    #[test]
    fn workers_are_handed_out_in_order_of_arrival() {
        let w = Arc::new(Workers::new(1));
        assert!(w.acquire_before(Instant::now() + Duration::from_secs(1)));
        let order = Arc::new(Mutex::new(Vec::new()));
        let mut threads = Vec::new();
        for k in 0..6 {
            let (mine, order) = (w.clone(), order.clone());
            threads.push(std::thread::spawn(move || {
                assert!(mine.acquire_before(Instant::now() + Duration::from_secs(30)));
                lock(&order).push(k);
                mine.release();
            }));
            // each waiter in the queue before the next one asks
            while lock(&w.queue).waiting.len() < k + 1 {
                std::thread::yield_now();
            }
        }
        w.release();
        for t in threads {
            t.join().unwrap();
        }
        assert_eq!(*lock(&order), vec![0, 1, 2, 3, 4, 5]);
        // one that gives up leaves the queue
        assert!(w.acquire_before(Instant::now() + Duration::from_secs(1)));
        assert!(!w.acquire_before(Instant::now() + Duration::from_millis(20)));
        assert!(lock(&w.queue).waiting.is_empty());
    }

    #[test]
    fn a_full_table_lets_go_of_its_oldest_reader_and_never_of_a_request_being_answered() {
        let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let addr = listener.local_addr().unwrap();
        let pair = || {
            let client = TcpStream::connect(addr).unwrap();
            let (server, _) = listener.accept().unwrap();
            (client, server)
        };
        let slots = Slots::new(2);
        let (c1, s1) = pair();
        let (_c2, s2) = pair();
        let (_c3, s3) = pair();
        let a = slots.admit(&s1).unwrap();
        let b = slots.admit(&s2).unwrap();
        slots.set_reading(b, false);
        // full: the oldest reader (a) goes, its client sees the connection end
        let c = slots.admit(&s3).unwrap();
        let mut buf = [0u8; 1];
        use std::io::Read;
        let mut c1 = c1;
        assert_eq!(c1.read(&mut buf).unwrap_or(0), 0);
        slots.set_reading(c, false);
        // full of requests being answered: no slot
        let (_c4, s4) = pair();
        assert!(slots.admit(&s4).is_none());
        slots.leave(b);
        slots.leave(c);
        slots.leave(a);
        assert!(slots.wait_empty(Duration::ZERO));
    }
}
