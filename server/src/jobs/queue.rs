//! The FIFO queue of jobs waiting for one of `max_jobs` run slots. A plain data structure: the
//! caller holds it under a lock and starts the jobs it hands out.

use std::collections::VecDeque;
use std::sync::Arc;

use sph_proto::Case;

use super::Job;

/// A job waiting to run, with what it needs to run.
#[derive(Debug)]
pub struct Pending {
    pub job: Arc<Job>,
    pub case: Case,
    pub case_json: String,
    /// From the blocks, or from a checkpoint (a job resumed after a restart, or continued).
    pub start: sph_runner::Start,
}

/// The queue refused a job: this many are already waiting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct QueueFull(pub usize);

#[derive(Debug)]
pub struct Queue {
    waiting: VecDeque<Pending>,
    running: usize,
    max_running: usize,
    max_waiting: usize,
}

impl Queue {
    pub fn new(max_running: usize, max_waiting: usize) -> Queue {
        Queue {
            waiting: VecDeque::new(),
            running: 0,
            max_running: max_running.max(1),
            max_waiting,
        }
    }

    /// Whether a new job would be accepted: a run slot is free, or the queue has room.
    pub fn check_room(&self) -> Result<(), QueueFull> {
        if self.running < self.max_running || self.waiting.len() < self.max_waiting {
            Ok(())
        } else {
            Err(QueueFull(self.waiting.len()))
        }
    }

    /// Appends a job (after [`Queue::check_room`]).
    pub fn push(&mut self, job: Pending) -> Result<(), QueueFull> {
        self.check_room()?;
        self.waiting.push_back(job);
        Ok(())
    }

    /// Appends a job found queued at start-up, whatever the queue's length: it was accepted
    /// once and is not refused now.
    pub fn requeue(&mut self, job: Pending) {
        self.waiting.push_back(job);
    }

    /// Puts a job ahead of every waiting one: a job that was running when the server stopped
    /// takes a slot again before those that were waiting.
    pub fn resume_first(&mut self, jobs: Vec<Pending>) {
        for job in jobs.into_iter().rev() {
            self.waiting.push_front(job);
        }
    }

    /// The next job to start, if a slot is free; it then counts as running.
    pub fn start_next(&mut self) -> Option<Pending> {
        if self.running >= self.max_running {
            return None;
        }
        let next = self.waiting.pop_front()?;
        self.running += 1;
        Some(next)
    }

    /// A running job finished: its slot is free.
    pub fn finished(&mut self) {
        self.running = self.running.saturating_sub(1);
    }

    /// Takes a waiting job out of the queue (to cancel it).
    pub fn remove(&mut self, id: &str) -> Option<Pending> {
        let index = self.waiting.iter().position(|p| p.job.id == id)?;
        self.waiting.remove(index)
    }

    pub fn waiting(&self) -> usize {
        self.waiting.len()
    }

    pub fn running(&self) -> usize {
        self.running
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_proto::{parse_case, JobInfo, JobStatus, Limits};

    const CASE: &str = r#"{"name":"q","dimension":1,
        "domain":{"min":[0.0],"max":[1.0],"boundaries":["periodic"]},
        "particles":[{"box":{"min":[0.0],"max":[1.0]},"spacing":0.1,"density":1.0,"pressure":1.0}],
        "time":{"end":0.1}}"#;

    fn pending(id: &str) -> Pending {
        let info = JobInfo {
            id: id.into(),
            name: "q".into(),
            status: JobStatus::Queued,
            step: 0,
            t: 0.0,
            t_end: 0.1,
            particles: 10,
            created: String::new(),
            started: None,
            finished: None,
            error: None,
            resumed: Vec::new(),
            checkpoint: None,
        };
        Pending {
            job: Arc::new(Job::new(info, None)),
            case: parse_case(CASE, &Limits::default()).unwrap(),
            case_json: CASE.into(),
            start: sph_runner::Start::Fresh,
        }
    }

    #[test]
    fn first_in_first_out_within_the_slots() {
        let mut q = Queue::new(2, 10);
        for id in ["a", "b", "c"] {
            q.push(pending(id)).unwrap();
        }
        assert_eq!(q.start_next().unwrap().job.id, "a");
        assert_eq!(q.start_next().unwrap().job.id, "b");
        assert!(q.start_next().is_none(), "both slots are taken");
        q.finished();
        assert_eq!(q.start_next().unwrap().job.id, "c");
        assert_eq!((q.running(), q.waiting()), (2, 0));
    }

    #[test]
    fn full_only_when_every_slot_runs_and_the_queue_is_full() {
        let mut q = Queue::new(1, 1);
        q.push(pending("a")).unwrap();
        q.start_next().unwrap();
        q.push(pending("b")).unwrap();
        assert_eq!(q.push(pending("c")).unwrap_err(), QueueFull(1));
        let mut no_queue = Queue::new(1, 0);
        no_queue.push(pending("a")).unwrap();
        no_queue.start_next().unwrap();
        assert!(no_queue.push(pending("b")).is_err());
    }

    #[test]
    fn a_waiting_job_can_be_removed() {
        let mut q = Queue::new(1, 5);
        q.push(pending("a")).unwrap();
        q.push(pending("b")).unwrap();
        assert_eq!(q.remove("b").unwrap().job.id, "b");
        assert!(q.remove("b").is_none());
        assert_eq!(q.waiting(), 1);
    }
}
