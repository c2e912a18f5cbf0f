//! A frame's jobs, kept in the runs the planners made them in. A crowded frame plans
//! hundreds of thousands of jobs (ten thousand spheres: 200 thousand, 28 MB), and putting
//! the runs together in one vector held them twice at the frame's memory peak.

use std::ops::Index;

use crate::plan::Job;

/// The jobs, numbered across the runs in order.
pub struct Jobs {
    runs: Vec<Vec<Job>>,
    /// The number of each run's first job.
    starts: Vec<usize>,
    len: usize,
}

impl Jobs {
    /// The runs in order; empty ones are dropped.
    pub fn new(runs: Vec<Vec<Job>>) -> Jobs {
        let runs: Vec<Vec<Job>> = runs.into_iter().filter(|r| !r.is_empty()).collect();
        let mut starts = Vec::with_capacity(runs.len());
        let mut len = 0;
        for run in &runs {
            starts.push(len);
            len += run.len();
        }
        Jobs { runs, starts, len }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Every job, by number.
    pub fn iter(&self) -> impl Iterator<Item = &Job> {
        self.runs.iter().flatten()
    }
}

impl Index<usize> for Jobs {
    type Output = Job;

    fn index(&self, j: usize) -> &Job {
        let run = self.starts.partition_point(|s| *s <= j) - 1;
        &self.runs[run][j - self.starts[run]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::Dice;

    fn job(prim: usize) -> Job {
        Job {
            prim,
            dice: Dice::Batch(Vec::new()),
            rect: [0.0; 4],
            near: 0.0,
        }
    }

    #[test]
    fn jobs_are_numbered_across_runs_in_order() {
        let jobs = Jobs::new(vec![
            vec![job(0), job(1)],
            Vec::new(),
            vec![job(2)],
            vec![job(3), job(4), job(5)],
        ]);
        assert_eq!(jobs.len(), 6);
        for j in 0..6 {
            assert_eq!(jobs[j].prim, j);
        }
        let prims: Vec<usize> = jobs.iter().map(|j| j.prim).collect();
        assert_eq!(prims, [0, 1, 2, 3, 4, 5]);
    }
}
