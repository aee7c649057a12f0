//! §2.1.3, the GridWorld: Figs. 2.3–2.5 and the 27-configuration table, over
//! `Budget::gridworld_seeds` seeds (mean and worst), by `gridworld::Experiment`.

use gridworld::{Config, Evaluation, Experiment, Grid, builtin, evaluate};
use rayon::prelude::*;

use super::{Ctx, Item, Table, mean_worst};
use crate::svg::{self, ArrowGrid, HeatMap, LineChart, Panel, Svg};

const SECTION: &str = "§2.1.3 GridWorld";

/// The hyper-parameter values of §2.1.3.
const ALPHAS: [f32; 3] = [0.1, 0.2, 0.3];
const GAMMAS: [f32; 3] = [0.8, 0.9, 0.99];
const EPSILONS: [f32; 3] = [0.1, 0.2, 0.3];

struct Run {
    exp: Experiment,
    eval: Evaluation,
}

fn run(grid: &Grid, c: Config) -> Run {
    let mut exp = Experiment::new(grid.clone(), c);
    exp.run();
    let eval = evaluate(grid, exp.table());
    Run { exp, eval }
}

fn label(c: &Config) -> String {
    format!("α {} γ {} ε {}", c.alpha, c.gamma, c.epsilon)
}

fn mean_last(v: &[u32], n: usize) -> f64 {
    let t = &v[v.len().saturating_sub(n)..];
    t.iter().map(|&x| x as f64).sum::<f64>() / t.len().max(1) as f64
}

fn heat(grid: &Grid, r: &Run) -> HeatMap {
    svg::gridworld_visits(grid, r.exp.visits(), &label(r.exp.config()))
}

fn arrows(grid: &Grid, r: &Run, title: &str) -> ArrowGrid {
    svg::gridworld_policy(grid, &r.exp.policy(), &r.eval, title)
}

fn curve(values: Vec<f64>, title: &str, y: &str) -> LineChart {
    svg::episode_curve(title, y, &values)
}

/// Figs. 2.3–2.5 and the 27-configuration table.
pub fn gridworld(ctx: &Ctx) -> Result<Vec<Item>, String> {
    let b = ctx.budget;
    let a = builtin("A").ok_or("no built-in maze A")?;
    let base = Config {
        episodes: b.gridworld_episodes,
        seed: ctx.seed,
        ..Config::default()
    };
    let seeds: Vec<u64> = (0..b.gridworld_seeds).map(|k| ctx.seed + k).collect();
    let configs: Vec<Config> = ALPHAS
        .iter()
        .flat_map(|&alpha| {
            GAMMAS.iter().flat_map(move |&gamma| {
                EPSILONS.iter().map(move |&epsilon| Config {
                    alpha,
                    gamma,
                    epsilon,
                    ..base
                })
            })
        })
        .collect();
    // Every configuration × seed on maze A, in parallel.
    let jobs: Vec<(usize, u64)> = (0..configs.len())
        .flat_map(|c| seeds.iter().map(move |&s| (c, s)))
        .collect();
    let stats: Vec<(usize, f64, f64, f64, bool)> = jobs
        .par_iter()
        .map(|&(c, s)| {
            let r = run(
                &a,
                Config {
                    seed: s,
                    ..configs[c]
                },
            );
            (
                c,
                r.exp.total_steps() as f64,
                mean_last(r.exp.steps_per_episode(), 50),
                r.eval.optimal_ratio,
                r.eval.reached_all,
            )
        })
        .collect();
    let final_c = Config::default();
    let mut table = Table::new(&[
        "α",
        "γ",
        "ε",
        "total steps (mean / worst)",
        "steps, last 50 episodes (mean / worst)",
        "greedy reaches the goal from every cell",
        "cells on a shortest path (mean / worst)",
    ]);
    let mut by_total = Vec::new();
    for (ci, c) in configs.iter().enumerate() {
        let rows: Vec<_> = stats.iter().filter(|s| s.0 == ci).collect();
        let total: Vec<f64> = rows.iter().map(|s| s.1).collect();
        let last: Vec<f64> = rows.iter().map(|s| s.2).collect();
        let opt: Vec<f64> = rows.iter().map(|s| s.3).collect();
        let all = rows.iter().filter(|s| s.4).count();
        let (tm, tw) = mean_worst(&total, false);
        let (lm, lw) = mean_worst(&last, false);
        let (om, ow) = mean_worst(&opt, true);
        by_total.push((tm, ci));
        let mark =
            if c.alpha == final_c.alpha && c.gamma == final_c.gamma && c.epsilon == final_c.epsilon
            {
                " (thesis)"
            } else {
                ""
            };
        table.row(vec![
            format!("{}{mark}", c.alpha),
            c.gamma.to_string(),
            c.epsilon.to_string(),
            format!("{tm:.0} / {tw:.0}"),
            format!("{lm:.1} / {lw:.1}"),
            format!("{all} of {}", rows.len()),
            format!("{:.0} % / {:.0} %", om * 100.0, ow * 100.0),
        ]);
    }
    by_total.sort_by(|x, y| x.0.total_cmp(&y.0));
    let rank = by_total
        .iter()
        .position(|&(_, ci)| {
            let c = configs[ci];
            c.alpha == final_c.alpha && c.gamma == final_c.gamma && c.epsilon == final_c.epsilon
        })
        .map_or(0, |p| p + 1);
    let best = configs[by_total[0].1];
    let nseeds = seeds.len();

    // Fig. 2.3: the thesis's choice against a low-α, low-γ, high-ε one, seed `ctx.seed`.
    let slow = Config {
        alpha: 0.1,
        gamma: 0.8,
        epsilon: 0.3,
        ..base
    };
    let fin = base;
    let r_slow = run(&a, slow);
    let r_fin = run(&a, fin);
    let mut panels: Vec<LineChart> = Vec::new();
    for r in [&r_slow, &r_fin] {
        let c = r.exp.config();
        panels.push(curve(
            r.exp
                .steps_per_episode()
                .iter()
                .map(|&v| v as f64)
                .collect(),
            &format!("Steps per episode — {}", label(c)),
            "steps",
        ));
        panels.push(curve(
            r.exp
                .reward_per_episode()
                .iter()
                .map(|&v| v as f64)
                .collect(),
            &format!("Reward sum per episode — {}", label(c)),
            "reward sum",
        ));
    }
    let refs: Vec<&dyn Panel> = panels.iter().map(|p| p as &dyn Panel).collect();
    let f23 = ctx.svg(
        "fig-2.3.svg",
        &Svg::grid(
            Some("Fig. 2.3: maze A, (a) α 0.1 γ 0.8 ε 0.3, (b) α 0.3 γ 0.99 ε 0.1"),
            &refs,
            2,
            560.0,
            300.0,
        ),
    )?;
    let mut i23 = Item::new(
        "fig-2.3",
        SECTION,
        "Fig. 2.3",
        "Hyperparameters evaluation.",
    );
    i23.thesis = "Steps fall and reward sums rise over the episodes; higher α and γ converge faster, a higher ε explores more and converges later and less surely.".into();
    i23.ours = format!(
        "Mean steps over the last 50 of {} episodes (seed {}): {:.1} with α 0.3 γ 0.99 ε 0.1, {:.1} with α 0.1 γ 0.8 ε 0.3.",
        b.gridworld_episodes,
        ctx.seed,
        mean_last(r_fin.exp.steps_per_episode(), 50),
        mean_last(r_slow.exp.steps_per_episode(), 50)
    );
    i23.differs = "The thesis's figure does not name the configuration of its panel (a); ours is the slowest corner of its grid.".into();
    i23.command = format!(
        "`{}` (the same runs: `hrlnav gridworld --maze A --svg DIR` and `--alpha 0.1 --gamma 0.8 --epsilon 0.3`)",
        ctx.command("ch2")
    );
    i23.figures.push(f23);

    // Fig. 2.4: heat maps in maze A for four configurations.
    let four = [
        (0.1, 0.8, 0.1),
        (0.1, 0.8, 0.3),
        (0.3, 0.99, 0.1),
        (0.3, 0.99, 0.3),
    ];
    let runs4: Vec<Run> = four
        .par_iter()
        .map(|&(alpha, gamma, epsilon)| {
            run(
                &a,
                Config {
                    alpha,
                    gamma,
                    epsilon,
                    ..base
                },
            )
        })
        .collect();
    let maps: Vec<HeatMap> = runs4.iter().map(|r| heat(&a, r)).collect();
    let refs: Vec<&dyn Panel> = maps.iter().map(|p| p as &dyn Panel).collect();
    let f24 = ctx.svg(
        "fig-2.4.svg",
        &Svg::grid(
            Some("Fig. 2.4: visits per cell in maze A"),
            &refs,
            2,
            420.0,
            440.0,
        ),
    )?;
    let visits: Vec<u64> = runs4.iter().map(|r| r.exp.total_steps()).collect();
    let mut i24 = Item::new("fig-2.4", SECTION, "Fig. 2.4", "Heat maps in Maze A.");
    i24.thesis = "With low α and γ the agent visits the cells much more often; higher α and γ explore the map more uniformly.".into();
    i24.ours = format!(
        "Visits summed over maze A (seed {}): {} (α 0.1 γ 0.8 ε 0.1), {} (α 0.1 γ 0.8 ε 0.3), {} (α 0.3 γ 0.99 ε 0.1), {} (α 0.3 γ 0.99 ε 0.3).",
        ctx.seed, visits[0], visits[1], visits[2], visits[3]
    );
    i24.differs = "The thesis does not name its four configurations; ours are the corners of low and high α, γ at ε 0.1 and 0.3.".into();
    i24.command = format!("`{}`", ctx.command("ch2"));
    i24.figures.push(f24);

    // Fig. 2.5: greedy policies on A–D with the thesis's final choice, over the seeds.
    let mut grids = Vec::new();
    let mut per_maze = Table::new(&[
        "maze",
        "greedy reaches the goal from every cell",
        "cells on a shortest path (mean / worst)",
        "extra steps where not (mean)",
    ]);
    let mut all_ok = 0;
    for name in ["A", "B", "C", "D"] {
        let g = builtin(name).ok_or_else(|| format!("no built-in maze {name}"))?;
        let rs: Vec<Run> = seeds
            .par_iter()
            .map(|&s| run(&g, Config { seed: s, ..base }))
            .collect();
        let ok = rs.iter().filter(|r| r.eval.reached_all).count();
        all_ok += ok;
        let opt: Vec<f64> = rs.iter().map(|r| r.eval.optimal_ratio).collect();
        let (om, ow) = mean_worst(&opt, true);
        let excess = rs.iter().map(|r| r.eval.mean_excess_steps).sum::<f64>() / rs.len() as f64;
        per_maze.row(vec![
            name.into(),
            format!("{ok} of {}", rs.len()),
            format!("{:.0} % / {:.0} %", om * 100.0, ow * 100.0),
            format!("{excess:.2}"),
        ]);
        grids.push(arrows(
            &g,
            &rs[0],
            &format!("Maze {name}, seed {} (tinted: not shortest)", ctx.seed),
        ));
    }
    let refs: Vec<&dyn Panel> = grids.iter().map(|p| p as &dyn Panel).collect();
    let f25 = ctx.svg(
        "fig-2.5.svg",
        &Svg::grid(
            Some("Fig. 2.5: greedy policies, α 0.3 γ 0.99 ε 0.1"),
            &refs,
            2,
            420.0,
            440.0,
        ),
    )?;
    let mut i25 = Item::new(
        "fig-2.5",
        SECTION,
        "Fig. 2.5",
        "Final result of the agent training.",
    );
    i25.thesis =
        "From every state the agent reaches the goal; some paths are not optimal but very close."
            .into();
    i25.ours = format!(
        "The greedy policy reaches the goal from every cell in {all_ok} of {} runs (4 mazes × {nseeds} seeds).",
        4 * nseeds
    );
    i25.differs =
        "The thesis shows one run per maze; ours counts cells off a shortest path over the seeds."
            .into();
    i25.command = format!(
        "`{}` (one of them: `hrlnav gridworld --maze B --seed S --svg DIR`)",
        ctx.command("ch2")
    );
    i25.figures.push(f25);
    i25.tables.push(per_maze);

    let mut it = Item::new(
        "table-2.1.3",
        SECTION,
        "§2.1.3, 27 configurations",
        "α ∈ {0.1, 0.2, 0.3} × γ ∈ {0.8, 0.9, 0.99} × ε ∈ {0.1, 0.2, 0.3} on maze A.",
    );
    it.thesis = "Final choice α 0.3, γ 0.99, ε 0.1.".into();
    it.ours = format!(
        "The thesis's choice ranks {rank} of 27 by mean total steps over {nseeds} seeds; the fewest: {}.",
        label(&best)
    );
    it.differs = "The thesis chose by eye from its curves; we rank by total steps to the end of training, mean over seeds.".into();
    it.command = format!(
        "`{}` (one seed: `hrlnav gridworld --maze A --sweep --seed S`)",
        ctx.command("ch2")
    );
    it.tables.push(table);
    Ok(vec![i23, i24, i25, it])
}
