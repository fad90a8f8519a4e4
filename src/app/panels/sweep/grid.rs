//! A sweep being run or last run: its cells queued on the pool a few per
//! request, booked as they arrive, and fingerprinted once all are in.

use crate::sim::Outcome;
use crate::study::sweep::{self, Axis, Cell};
use crate::study::work::{Reply, Request};

use crate::app::pool::batch::Batch;
use crate::app::pool::{Owner, Pool};
use crate::app::scenario::Scenario;

/// Cells per request: each cell is ~2.3 ms of work in a web worker, so a
/// request is ~40 ms: its messages cost little beside it, Cancel stays
/// prompt, and the pool's [`PER_WORKER`](crate::app::pool) requests in a
/// worker's hand (~1.2 s) outlast the page's longest software-rendered
/// frame. (Four cells a request with sixteen in hand: 6.1-9.5 s for the 50×50
/// sweep on two workers; sixteen with 32 in hand: 4.2-4.9 s.)
const CELLS_PER_REQUEST: usize = 16;

/// A sweep's axes, its cells as they arrive, and how long it took.
pub struct Grid {
    pub x: Axis,
    pub y: Axis,
    /// Row-major, x fastest; `None` until the cell's reply arrives.
    pub cells: Vec<Option<Cell>>,
    pub done: usize,
    /// The run, each request keyed by its first cell and count.
    pub batch: Batch<(usize, usize)>,
    /// The sweep's wall time once finished (s).
    pub took: Option<f64>,
    /// FNV-1a of the cells' bytes once all are in: equal sweeps, equal bits.
    pub fingerprint: Option<u64>,
    /// Each cell's simulated time (s): what "stabilised" is judged by.
    pub horizon: f64,
}

impl Grid {
    /// Queues every cell of `base` over the axes, a few per request.
    pub fn start(base: &Scenario, x: &Axis, y: &Axis, pool: &mut Pool) -> Grid {
        let total = x.n * y.n;
        let mut batch = Batch::new(Owner::Sweep, pool);
        for first in (0..total).step_by(CELLS_PER_REQUEST) {
            let count = CELLS_PER_REQUEST.min(total - first);
            let scenarios = (first..first + count)
                .map(|k| sweep::cell_scenario(base, x, k % x.n, y, k / x.n))
                .collect();
            batch.submit(pool, &Request::Outcomes(scenarios), (first, count));
        }
        Grid {
            x: x.clone(),
            y: y.clone(),
            cells: vec![None; total],
            done: 0,
            batch,
            took: None,
            fingerprint: None,
            horizon: base.t_end,
        }
    }

    pub fn running(&self) -> bool {
        self.batch.running()
    }

    /// Books the replies that arrived.
    pub fn receive(&mut self, pool: &mut Pool) {
        for ((first, count), reply) in self.batch.receive(pool) {
            let outcomes = match reply {
                Ok(Reply::Outcomes(o)) if o.len() == count => Ok(o),
                Ok(_) => Err("a worker answered another request".to_owned()),
                Err(e) => Err(e),
            };
            for k in first..first + count {
                let (x, y) = (self.x.value(k % self.x.n), self.y.value(k / self.x.n));
                self.cells[k] = Some(match &outcomes {
                    Ok(o) => Cell::new(x, y, o[k - first].clone()),
                    Err(e) => Cell::new(x, y, Outcome::failed(e.clone())),
                });
                self.done += 1;
            }
        }
        if self.done == self.cells.len() && self.took.is_none() {
            let took = self.batch.elapsed();
            self.took = Some(took);
            let bytes = crate::study::work::encode(0, &self.cells);
            self.fingerprint = Some(bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
                (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
            }));
            log::info!(
                "sweep: {} cells in {took:.3} s on {}",
                self.done,
                self.batch.ran_on()
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_cell_of_the_apps_sweep_is_the_clis_cell() {
        // The pool's threads, as the app runs a sweep natively.
        let ctx = eframe::egui::Context::default();
        let mut pool = Pool::new(&ctx, Some(2), false);
        let base = Scenario::default();
        let x = Axis::parse("k1=0.5:2:4").unwrap();
        let y = Axis::parse("alpha=0.1:0.35:3").unwrap();
        let mut g = Grid::start(&base, &x, &y, &mut pool);
        for _ in 0..6000 {
            pool.pump(&ctx);
            g.receive(&mut pool);
            if g.done == g.cells.len() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        assert_eq!(g.done, 12, "the sweep finished");
        let mut verdicts = [0; 2];
        for (k, cell) in g.cells.iter().enumerate() {
            let cli = sweep::cell(&base, &x, k % x.n, &y, k / x.n);
            let app = cell.as_ref().unwrap();
            assert_eq!(app, &cli, "cell {k}");
            verdicts[usize::from(app.stabilised())] += 1;
        }
        assert!(
            verdicts[0] > 0 && verdicts[1] > 0,
            "both verdicts: {verdicts:?}"
        );
    }
}
