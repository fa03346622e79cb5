//! Design optimisation (`blastsph optimise`): the values of one or two case keys within
//! bounds that minimise a measured quantity of a run (optionally per unit of another, for
//! example the peak at a gauge per kg of water), by Brent's method for one key and
//! Nelder-Mead for two (the `argmin` crate). Every run is cached by its parameters, so no
//! point is run twice; the points a method asks for together (the first simplex) run in
//! parallel. The path (every point tried and its measures) and the optimum are written as
//! a table (`optimise.md`, `optimise.csv`) and a figure (`optimise.png`).
//!
//! The optimiser sees runs only through [`Evaluate`]: [`CaseEvaluator`] runs a case, and
//! the tests put an analytic function with a known minimum in its place.

use crate::job::observer::RunObserver;
use crate::job::sweep::{self, Point};
use crate::measure::summary::{Status, Summary};
use crate::output::files;
use crate::output::plot::{Plot, Series};
use crate::setup::case::CaseSource;
use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::brent::BrentOpt;
use argmin::solver::neldermead::NelderMead;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// One optimised key and its bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct Bound {
    pub key: String,
    pub lo: f64,
    pub hi: f64,
}

/// Parses `--param KEY=lo:hi`.
pub fn parse_bound(spec: &str) -> Result<Bound, String> {
    let err = || format!("--param {spec}: expected KEY=lo:hi with finite lo < hi");
    let (key, range) = spec.split_once('=').ok_or_else(err)?;
    let (a, b) = range.split_once(':').ok_or_else(err)?;
    let (lo, hi) = (
        a.trim().parse::<f64>().map_err(|_| err())?,
        b.trim().parse::<f64>().map_err(|_| err())?,
    );
    if !(lo.is_finite() && hi.is_finite() && lo < hi) || key.trim().is_empty() {
        return Err(err());
    }
    Ok(Bound {
        key: key.trim().to_string(),
        lo,
        hi,
    })
}

/// What is minimised: a measure of [`Summary::measures`], divided by `per` when given.
#[derive(Debug, Clone, PartialEq)]
pub struct Objective {
    pub measure: String,
    /// `mass.MATERIAL` (the material's mass in the run, kg or kg/m^(3-d)) or one of the
    /// optimised keys (its value).
    pub per: Option<String>,
}

/// A run's answer for the objective.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The measure, when the run has it.
    pub measure: Option<f64>,
    /// The divisor of `--per`, when asked for.
    pub per: Option<f64>,
    /// `completed`, or why not.
    pub status: String,
    /// The run's folder, if it wrote one.
    pub folder: Option<PathBuf>,
}

/// Evaluates batches of points (each a value per optimised key); the points of one batch
/// may run in parallel.
pub trait Evaluate: Sync {
    fn evaluate(&self, points: &[Vec<f64>]) -> anyhow::Result<Vec<Evaluation>>;
}

/// One point tried.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    pub params: Vec<f64>,
    pub eval: Evaluation,
    /// `measure / per` (or the measure); `None` when the run did not give it.
    pub objective: Option<f64>,
}

/// The result: the path of every point tried (in order) and the best of them.
#[derive(Debug, Clone)]
pub struct Optimisation {
    pub bounds: Vec<Bound>,
    pub objective: Objective,
    pub method: &'static str,
    pub trials: Vec<Trial>,
    /// Index into `trials`.
    pub best: Option<usize>,
    /// Why the search ended.
    pub termination: String,
}

/// The values of a point as the case file gets them (rounded to 6 significant digits, so
/// that the cache and the run folders agree with what was run).
fn rounded(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let p = 10f64.powi(5 - x.abs().log10().floor() as i32);
    (x * p).round() / p
}

/// The path (every point tried, in order) and the cache (a point's bits to its index in
/// the path).
type Tried = (Vec<Trial>, HashMap<Vec<u64>, usize>);

/// The cache and the path, shared by the cost function that the solver calls.
struct Search<'a, E: Evaluate> {
    bounds: &'a [Bound],
    objective: &'a Objective,
    evaluator: &'a E,
    max_runs: usize,
    state: Mutex<Tried>,
}

impl<E: Evaluate> Search<'_, E> {
    /// The point inside the bounds, rounded.
    fn clamp(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(self.bounds)
            .map(|(&v, b)| rounded(v.clamp(b.lo, b.hi)))
            .collect()
    }

    /// The objectives of `points` (already clamped), running the ones not in the cache in
    /// one batch.
    fn objectives(&self, points: &[Vec<f64>]) -> Result<Vec<f64>, ArgminError> {
        let key = |p: &Vec<f64>| p.iter().map(|v| v.to_bits()).collect::<Vec<u64>>();
        let todo: Vec<Vec<f64>> = {
            let st = self.state.lock().unwrap();
            let mut todo: Vec<Vec<f64>> = Vec::new();
            for p in points {
                if !st.1.contains_key(&key(p)) && !todo.contains(p) {
                    todo.push(p.clone());
                }
            }
            if st.0.len() + todo.len() > self.max_runs {
                return Err(ArgminError::msg(format!(
                    "--max-runs {} reached before the search converged",
                    self.max_runs
                )));
            }
            todo
        };
        if !todo.is_empty() {
            let evals = self
                .evaluator
                .evaluate(&todo)
                .map_err(|e| ArgminError::msg(e.to_string()))?;
            let mut st = self.state.lock().unwrap();
            for (p, eval) in todo.into_iter().zip(evals) {
                let objective = self.objective_of(&p, &eval);
                let k = key(&p);
                st.0.push(Trial {
                    params: p,
                    eval,
                    objective,
                });
                let idx = st.0.len() - 1;
                st.1.insert(k, idx);
            }
        }
        let st = self.state.lock().unwrap();
        points
            .iter()
            .map(|p| {
                let t = &st.0[st.1[&key(p)]];
                t.objective.ok_or_else(|| {
                    ArgminError::msg(format!(
                        "the run at {} gave no {}: {}",
                        label(self.bounds, &t.params),
                        self.objective.measure,
                        t.eval.status
                    ))
                })
            })
            .collect()
    }

    fn objective_of(&self, p: &[f64], e: &Evaluation) -> Option<f64> {
        let m = e.measure?;
        if self.objective.per.is_none() {
            return Some(m);
        }
        let d = divisor(self.bounds, self.objective, p, e)?;
        (d != 0.0).then(|| m / d)
    }

    /// The cost the solver sees: the objective at the clamped point, plus a penalty that
    /// grows with the distance outside the bounds (Nelder-Mead is unbounded).
    fn cost_of(&self, x: &[f64]) -> Result<f64, ArgminError> {
        let c = self.clamp(x);
        let f = self.objectives(std::slice::from_ref(&c))?[0];
        let out: f64 = x
            .iter()
            .zip(self.bounds)
            .map(|(&v, b)| ((b.lo - v).max(0.0) + (v - b.hi).max(0.0)) / (b.hi - b.lo))
            .sum();
        Ok(f + 10.0 * (1.0 + f.abs()) * out)
    }
}

/// The divisor of `--per` at a point: the optimised key's value, or the run's measured
/// divisor (a material's mass); `None` without `--per`.
fn divisor(bounds: &[Bound], objective: &Objective, p: &[f64], e: &Evaluation) -> Option<f64> {
    let per = objective.per.as_ref()?;
    match bounds.iter().position(|b| &b.key == per) {
        Some(k) => Some(p[k]),
        None => e.per,
    }
}

/// `KEY=v,KEY2=v2` of a point.
pub fn label(bounds: &[Bound], p: &[f64]) -> String {
    bounds
        .iter()
        .zip(p)
        .map(|(b, v)| format!("{}={}", b.key, v))
        .collect::<Vec<_>>()
        .join(",")
}

struct One<'a, 'b, E: Evaluate>(&'a Search<'b, E>);
impl<E: Evaluate> CostFunction for One<'_, '_, E> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, x: &f64) -> Result<f64, ArgminError> {
        self.0.cost_of(&[*x])
    }
}

struct Many<'a, 'b, E: Evaluate>(&'a Search<'b, E>);
impl<E: Evaluate> CostFunction for Many<'_, '_, E> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, ArgminError> {
        self.0.cost_of(x)
    }
}

/// Minimises `objective` over `bounds` (one key: Brent's method to a bracket of `tol` times
/// the range; two keys: Nelder-Mead from a simplex at the centre and a quarter range along
/// each key, until the simplex's objectives agree within `tol` of their scale), with at
/// most `max_runs` runs.
pub fn optimise<E: Evaluate>(
    bounds: &[Bound],
    objective: &Objective,
    evaluator: &E,
    tol: f64,
    max_runs: usize,
) -> anyhow::Result<Optimisation> {
    if bounds.is_empty() || bounds.len() > 2 {
        anyhow::bail!(
            "--param: one key (Brent's method) or two (Nelder-Mead), got {}",
            bounds.len()
        );
    }
    let search = Search {
        bounds,
        objective,
        evaluator,
        max_runs,
        state: Mutex::new((Vec::new(), HashMap::new())),
    };
    let (method, result) = if bounds.len() == 1 {
        let b = &bounds[0];
        let solver = BrentOpt::new(b.lo, b.hi).set_tolerance(1e-8, tol * (b.hi - b.lo));
        let r = Executor::new(One(&search), solver)
            .configure(|s| s.max_iters(max_runs as u64))
            .run();
        (
            "Brent",
            r.map(|r| r.state().get_termination_status().to_string()),
        )
    } else {
        let centre: Vec<f64> = bounds.iter().map(|b| 0.5 * (b.lo + b.hi)).collect();
        let mut simplex = vec![centre.clone()];
        for (k, b) in bounds.iter().enumerate() {
            let mut v = centre.clone();
            v[k] += 0.25 * (b.hi - b.lo);
            simplex.push(v);
        }
        // the first simplex in one batch (parallel runs); the solver then finds it cached
        let first: Vec<Vec<f64>> = simplex.iter().map(|v| search.clamp(v)).collect();
        search
            .objectives(&first)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let scale = {
            let st = search.state.lock().unwrap();
            st.0.iter()
                .filter_map(|t| t.objective)
                .map(f64::abs)
                .fold(0.0, f64::max)
        };
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(tol * scale.max(f64::MIN_POSITIVE))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let r = Executor::new(Many(&search), solver)
            .configure(|s| s.max_iters(max_runs as u64))
            .run();
        (
            "Nelder-Mead",
            r.map(|r| r.state().get_termination_status().to_string()),
        )
    };
    let (trials, _) = search.state.into_inner().unwrap();
    let best = trials
        .iter()
        .enumerate()
        .filter_map(|(k, t)| t.objective.map(|o| (k, o)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(k, _)| k);
    let termination = match result {
        Ok(s) => s,
        Err(e) => format!("stopped: {e}"),
    };
    Ok(Optimisation {
        bounds: bounds.to_vec(),
        objective: objective.clone(),
        method,
        trials,
        best,
        termination,
    })
}

/// Runs a case at each point (`KEY=value` overrides on top of `set`) into `out/LABEL`,
/// `jobs` at a time with `threads` each; a run that goes unphysical is an evaluation
/// without a measure, not an error.
pub struct CaseEvaluator<'a> {
    pub src: &'a CaseSource,
    pub bounds: &'a [Bound],
    pub objective: &'a Objective,
    pub set: &'a [String],
    pub out: &'a Path,
    pub jobs: usize,
    pub threads: usize,
    pub overwrite: bool,
    pub obs: &'a dyn RunObserver,
}

impl Evaluate for CaseEvaluator<'_> {
    fn evaluate(&self, points: &[Vec<f64>]) -> anyhow::Result<Vec<Evaluation>> {
        let pts: Vec<Point> = points
            .iter()
            .map(|p| {
                let mut o = self.set.to_vec();
                o.extend(
                    self.bounds
                        .iter()
                        .zip(p)
                        .map(|(b, v)| format!("{}={v}", b.key)),
                );
                Point {
                    label: label(self.bounds, p),
                    overrides: o,
                }
            })
            .collect();
        let sums = sweep::run_all(
            self.src,
            &pts,
            self.out,
            self.jobs.min(pts.len()).max(1),
            self.threads,
            self.overwrite,
            self.obs,
        )?;
        Ok(pts
            .iter()
            .zip(sums)
            .map(|(p, s)| self.evaluation(&s, self.out.join(sweep::folder_name(&p.label))))
            .collect())
    }
}

impl CaseEvaluator<'_> {
    fn evaluation(&self, s: &Summary, folder: PathBuf) -> Evaluation {
        let measure = s
            .measures()
            .into_iter()
            .find(|(n, _)| *n == self.objective.measure)
            .and_then(|(_, v)| v);
        let per = self.objective.per.as_deref().and_then(|p| {
            p.strip_prefix("mass.")
                .and_then(|mat| s.mass_by_material.get(mat).copied())
        });
        let unsettled = s.equilibrium().is_some_and(|e| !e.settled);
        let status = match (&s.status, measure) {
            (Status::Completed, Some(_)) if unsettled => "completed, not settled".to_string(),
            (Status::Completed, Some(_)) => "completed".to_string(),
            (Status::Completed, None) => format!("completed without {}", self.objective.measure),
            (st, _) => format!(
                "{st}: {}",
                s.error.as_deref().unwrap_or("no reason recorded")
            ),
        };
        Evaluation {
            measure,
            per,
            status,
            folder: Some(folder),
        }
    }
}

impl Optimisation {
    /// The path as a table: one row per point tried, in order.
    pub fn table(&self) -> sweep::Table {
        let mut header = vec!["run".to_string()];
        header.extend(self.bounds.iter().map(|b| b.key.clone()));
        header.push(self.objective.measure.clone());
        if let Some(p) = &self.objective.per {
            header.push(p.clone());
            header.push(format!("{} per {p}", self.objective.measure));
        }
        header.extend(["best", "status", "folder"].map(String::from));
        let fmt = |x: Option<f64>| x.map(|v| format!("{v:.5e}")).unwrap_or_else(|| "-".into());
        let rows = self
            .trials
            .iter()
            .enumerate()
            .map(|(k, t)| {
                let mut row = vec![(k + 1).to_string()];
                row.extend(t.params.iter().map(|v| format!("{v}")));
                row.push(fmt(t.eval.measure));
                if self.objective.per.is_some() {
                    row.push(fmt(divisor(
                        &self.bounds,
                        &self.objective,
                        &t.params,
                        &t.eval,
                    )));
                    row.push(fmt(t.objective));
                }
                row.push(if Some(k) == self.best { "*" } else { "" }.into());
                row.push(t.eval.status.clone());
                row.push(
                    t.eval
                        .folder
                        .as_ref()
                        .map(|f| f.display().to_string())
                        .unwrap_or_default(),
                );
                row
            })
            .collect();
        sweep::Table { header, rows }
    }

    /// The optimum in words.
    pub fn optimum_line(&self) -> String {
        match self.best {
            Some(k) => {
                let t = &self.trials[k];
                let what = match &self.objective.per {
                    Some(p) => format!("{} per {p}", self.objective.measure),
                    None => self.objective.measure.clone(),
                };
                format!(
                    "optimum: {} with {what} = {:.5e} (run {} of {}; {}: {})",
                    label(&self.bounds, &t.params),
                    t.objective.unwrap_or(f64::NAN),
                    k + 1,
                    self.trials.len(),
                    self.method,
                    self.termination
                )
            }
            None => format!(
                "no optimum: no run gave {} ({}: {})",
                self.objective.measure, self.method, self.termination
            ),
        }
    }

    /// Writes `optimise.csv`, `optimise.md` and `optimise.png` into `dir`; returns the
    /// Markdown text.
    pub fn write(&self, dir: &Path) -> anyhow::Result<String> {
        let table = self.table();
        table.write_csv(dir, "optimise")?;
        let mut md = format!(
            "Minimising {}{} over {} ({}; every run cached by its parameters)\n\n",
            self.objective.measure,
            self.objective
                .per
                .as_ref()
                .map(|p| format!(" per {p}"))
                .unwrap_or_default(),
            self.bounds
                .iter()
                .map(|b| format!("{} in [{}, {}]", b.key, b.lo, b.hi))
                .collect::<Vec<_>>()
                .join(", "),
            self.method
        );
        md += &table.markdown();
        md += &format!("\n{}\n", self.optimum_line());
        files::write_atomic(&dir.join("optimise.md"), |w| {
            std::io::Write::write_all(w, md.as_bytes())
        })?;
        self.figure(&dir.join("optimise.png"))?;
        Ok(md)
    }

    /// One key: the objective against it, every point tried, the optimum marked; two
    /// keys: the path through the plane of the two keys.
    fn figure(&self, path: &Path) -> std::io::Result<()> {
        let best = self.best.map(|k| &self.trials[k]);
        let plot = if self.bounds.len() == 1 {
            let mut pts: Vec<(f64, f64)> = self
                .trials
                .iter()
                .filter_map(|t| Some((t.params[0], t.objective?)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut p = Plot::new(
                format!("{} by {}", self.objective.measure, self.method),
                self.bounds[0].key.clone(),
                "objective",
            )
            .series(Series::line_markers("runs", pts));
            if let Some(t) = best {
                if let Some(o) = t.objective {
                    p = p.series(Series::markers("optimum", vec![(t.params[0], o)]));
                }
            }
            p
        } else {
            let pts: Vec<(f64, f64)> = self
                .trials
                .iter()
                .map(|t| (t.params[0], t.params[1]))
                .collect();
            let mut p = Plot::new(
                format!("path of {} ({})", self.method, self.objective.measure),
                self.bounds[0].key.clone(),
                self.bounds[1].key.clone(),
            )
            .series(Series::line_markers("runs in order", pts));
            if let Some(t) = best {
                p = p.series(Series::markers("optimum", vec![(t.params[0], t.params[1])]));
            }
            p
        };
        plot.write_png(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An analytic stand-in for the runs: counts its calls and batch sizes.
    struct Analytic<F: Fn(&[f64]) -> Option<f64> + Sync> {
        f: F,
        batches: Mutex<Vec<usize>>,
    }

    impl<F: Fn(&[f64]) -> Option<f64> + Sync> Evaluate for Analytic<F> {
        fn evaluate(&self, points: &[Vec<f64>]) -> anyhow::Result<Vec<Evaluation>> {
            self.batches.lock().unwrap().push(points.len());
            Ok(points
                .iter()
                .map(|p| {
                    let m = (self.f)(p);
                    Evaluation {
                        measure: m,
                        per: Some(2.0),
                        status: if m.is_some() { "completed" } else { "failed" }.into(),
                        folder: None,
                    }
                })
                .collect())
        }
    }

    fn analytic<F: Fn(&[f64]) -> Option<f64> + Sync>(f: F) -> Analytic<F> {
        Analytic {
            f,
            batches: Mutex::new(Vec::new()),
        }
    }

    fn objective(per: Option<&str>) -> Objective {
        Objective {
            measure: "m".into(),
            per: per.map(String::from),
        }
    }

    /// Brent's method on `(x - 1.3)^2 + 0.5` in [0.2, 2]: the optimum within the tolerance,
    /// every point run once, one at a time.
    #[test]
    fn brent_finds_the_minimum_of_a_parabola_and_runs_no_point_twice() {
        let e = analytic(|p: &[f64]| Some((p[0] - 1.3).powi(2) + 0.5));
        let b = [parse_bound("chamber.water=0.2:2").unwrap()];
        let o = optimise(&b, &objective(None), &e, 1e-3, 40).unwrap();
        let best = &o.trials[o.best.unwrap()];
        assert!((best.params[0] - 1.3).abs() < 5e-3, "{:?}", best.params);
        assert!((best.objective.unwrap() - 0.5).abs() < 1e-4);
        let mut seen: Vec<u64> = o.trials.iter().map(|t| t.params[0].to_bits()).collect();
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), o.trials.len(), "a point ran twice");
        assert!(e.batches.lock().unwrap().iter().all(|&n| n == 1));
        assert!(o.trials.len() < 30, "{} runs", o.trials.len());
    }

    /// `--per` divides by the optimised key's value: `(x - 2)^2 + 1` per `x` has its
    /// minimum at `x = sqrt 5`; per a measured divisor (2 here) the minimum stays at 2.
    #[test]
    fn per_divides_the_measure() {
        let e = analytic(|p: &[f64]| Some((p[0] - 2.0).powi(2) + 1.0));
        let b = [parse_bound("w=0.5:4").unwrap()];
        let o = optimise(&b, &objective(Some("w")), &e, 1e-4, 60).unwrap();
        let x = o.trials[o.best.unwrap()].params[0];
        assert!((x - 5f64.sqrt()).abs() < 5e-3, "{x}");
        let o = optimise(&b, &objective(Some("mass.water")), &e, 1e-4, 60).unwrap();
        let t = &o.trials[o.best.unwrap()];
        assert!((t.params[0] - 2.0).abs() < 5e-3 && (t.objective.unwrap() - 0.5).abs() < 1e-4);
    }

    /// Nelder-Mead on a shifted, rotated quadratic in two keys: the optimum found, the first
    /// simplex run as one batch of three, nothing run twice, and a start outside the
    /// optimum's quarter does not leave the bounds.
    #[test]
    fn nelder_mead_finds_the_minimum_of_a_quadratic_in_two_keys() {
        let f = |p: &[f64]| {
            let (x, y) = (p[0] - 0.7, p[1] - 3.0);
            Some(2.0 * x * x + x * y + y * y + 10.0)
        };
        let e = analytic(f);
        let b = [
            parse_bound("chamber.gap=0:2").unwrap(),
            parse_bound("chamber.water=0.5:4").unwrap(),
        ];
        let o = optimise(&b, &objective(None), &e, 1e-6, 200).unwrap();
        let best = &o.trials[o.best.unwrap()];
        assert!(
            (best.params[0] - 0.7).abs() < 2e-2 && (best.params[1] - 3.0).abs() < 2e-2,
            "{:?} ({})",
            best.params,
            o.termination
        );
        assert_eq!(e.batches.lock().unwrap()[0], 3);
        for t in &o.trials {
            assert!((0.0..=2.0).contains(&t.params[0]) && (0.5..=4.0).contains(&t.params[1]));
        }
        let mut keys: Vec<(u64, u64)> = o
            .trials
            .iter()
            .map(|t| (t.params[0].to_bits(), t.params[1].to_bits()))
            .collect();
        keys.sort();
        keys.dedup();
        assert_eq!(keys.len(), o.trials.len(), "a point ran twice");
    }

    /// A minimum on the bound (the measure falls towards the upper end) is found there.
    #[test]
    fn a_minimum_on_the_bound_is_found_on_it() {
        let e = analytic(|p: &[f64]| Some(5.0 - p[0]));
        let b = [parse_bound("w=0:3").unwrap()];
        let o = optimise(&b, &objective(None), &e, 1e-3, 40).unwrap();
        assert!(o.trials[o.best.unwrap()].params[0] > 2.99);
    }

    /// A run without the measure stops the search with the reason, keeping the path; a cap
    /// on the runs stops it too; bad bounds are refused.
    #[test]
    fn failures_stop_the_search_and_say_why() {
        let e = analytic(|p: &[f64]| (p[0] < 1.0).then_some(p[0]));
        let b = [parse_bound("w=0:3").unwrap()];
        let o = optimise(&b, &objective(None), &e, 1e-3, 40).unwrap();
        assert!(o.termination.contains("gave no m"), "{}", o.termination);
        assert!(!o.trials.is_empty());
        let e = analytic(|p: &[f64]| Some((p[0] - 1.0).powi(2)));
        let o = optimise(&b, &objective(None), &e, 1e-9, 3).unwrap();
        assert!(o.termination.contains("--max-runs 3"), "{}", o.termination);
        assert_eq!(o.trials.len(), 3);
        for bad in ["w=1:1", "w=2:1", "w", "w=a:b", "=0:1", "w=0:inf"] {
            assert!(parse_bound(bad).is_err(), "{bad}");
        }
    }
}
