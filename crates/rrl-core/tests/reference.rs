//! The optimised step against a literal, slow transcription of MODEL.md §1.2 (naive windows,
//! division for normalisation, no flushing), run side by side on the same noise.
//! They agree to f32 rounding; the first divergence names the quantity. The edge
//! cases at the end cover a one-unit field, no competition, empty and full masks,
//! κ = 0, non-integer exponents, negative and zero inputs, the reset of a column that
//! sums to 0, and 2000 steps without re-synchronising the two.
#![allow(clippy::needless_range_loop)] // the reference indexes as MODEL.md writes it

use rrl_core::{Network, NetworkConfig, NetworkState, NoiseRng};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Columns of W / rows of W' the reference reset to 1/b because they summed to 0.
static RESETS: AtomicUsize = AtomicUsize::new(0);

/// MODEL.md §1.2 written out as plainly as possible, on a copy of the state.
struct Reference {
    c: NetworkConfig,
    s: NetworkState,
}

impl Reference {
    fn step(&mut self, rng: &mut NoiseRng, input: &[f32], r: f32) -> (usize, f32, Vec<f32>) {
        let (c, s) = (self.c, &mut self.s);
        let (ni, nf, na) = (c.n_inputs, c.n_features, c.n_actions);
        // 1-3
        let mut f = vec![0.0f32; nf];
        let mut z = vec![0.0f32; nf];
        for j in 0..nf {
            let mut zj = 0.0f32;
            for i in 0..ni {
                zj += s.w_in[i * nf + j] * input[i];
            }
            z[j] = zj + rng.symmetric(c.noise_f);
        }
        for j in 0..nf {
            let theta = s.max_z[j].max(z[j]) - c.offset;
            f[j] = if z[j] <= 0.0 {
                0.0
            } else if z[j] >= theta {
                z[j]
            } else {
                theta * libm::powf(z[j] / theta, c.scale)
            };
        }
        // 4-5
        let win: Vec<bool> = (0..nf)
            .map(|j| {
                let lo = j.saturating_sub(c.neighborhood);
                let hi = (j + c.neighborhood).min(nf - 1);
                f[j] > 0.0 && (lo..=hi).all(|m| f[j] >= f[m])
            })
            .collect();
        let g: Vec<f32> = (0..nf)
            .map(|j| {
                if win[j] {
                    return f[j];
                }
                let lo = j.saturating_sub(c.local_neighborhood);
                let hi = (j + c.local_neighborhood).min(nf - 1);
                let best = (lo..=hi)
                    .filter(|&m| m != j && win[m])
                    .map(|m| f[m])
                    .fold(None, |a: Option<f32>, b| Some(a.map_or(b, |a| a.max(b))));
                best.map_or(0.0, |b| c.gamma * b)
            })
            .collect();
        // 6
        let dot = |a: &[f32], b: &[f32]| a.iter().zip(b).fold(0.0f32, |acc, (x, y)| acc + x * y);
        let p_new = dot(&g, &s.pred_w);
        let mut r_int = 0.0;
        if s.has_prev {
            let rr = r + c.lambda * p_new - s.p;
            r_int = rr;
            for j in 0..nf {
                s.pred_w[j] += c.mu * rr * s.pred_trace[j];
            }
            let mut m = vec![0.0f32; nf];
            for j in 0..nf {
                s.solid[j] += rr.max(0.0) * s.g[j];
                m[j] = libm::expf(-c.accum_rate * s.solid[j]);
            }
            // Beyond MODEL.md §1.2: eq. 24-25 learn from R' + β·min(R, 0) (`direct_punishment`).
            let rr = rr + c.direct_punishment * r.min(0.0);
            for j in 0..nf {
                let mut sum = 0.0f32;
                for i in 0..ni {
                    let w = &mut s.w_in[i * nf + j];
                    *w = (*w + c.alpha * rr * s.elig_in[i * nf + j] * m[j]).max(0.0);
                    sum += *w;
                }
                let b = (0..ni).filter(|&i| s.mask_in[i * nf + j]).count() as f32;
                if sum == 0.0 {
                    RESETS.fetch_add(1, Ordering::Relaxed);
                }
                for i in 0..ni {
                    s.w_in[i * nf + j] = if sum != 0.0 {
                        s.w_in[i * nf + j] / sum
                    } else if s.mask_in[i * nf + j] {
                        1.0 / b
                    } else {
                        0.0
                    };
                }
            }
            for j in 0..nf {
                let mut sum = 0.0f32;
                for k in 0..na {
                    let w = &mut s.w_out[j * na + k];
                    *w = (*w + c.alpha_out * rr * s.elig_out[j * na + k] * m[j]).max(0.0);
                    sum += *w;
                }
                let b = (0..na).filter(|&k| s.mask_out[j * na + k]).count() as f32;
                if sum == 0.0 {
                    RESETS.fetch_add(1, Ordering::Relaxed);
                }
                for k in 0..na {
                    s.w_out[j * na + k] = if sum != 0.0 {
                        s.w_out[j * na + k] / sum
                    } else if s.mask_out[j * na + k] {
                        1.0 / b
                    } else {
                        0.0
                    };
                }
            }
        }
        // 8
        let mut best = 0;
        let mut votes = vec![0.0f32; na];
        for k in 0..na {
            let mut a = 0.0f32;
            for j in 0..nf {
                a += s.w_out[j * na + k] * g[j];
            }
            votes[k] = a + rng.symmetric(c.noise_a);
            if votes[k] > votes[best] {
                best = k;
            }
        }
        // 9-11
        let (ka, ko) = (c.kappa(), c.kappa_out());
        for i in 0..ni {
            for j in 0..nf {
                let e = &mut s.elig_in[i * nf + j];
                *e = ka * *e + (1.0 - ka) * input[i] * g[j] * s.w_in[i * nf + j];
            }
        }
        for j in 0..nf {
            for k in 0..na {
                let hat = if k == best { 1.0 } else { 0.0 };
                let e = &mut s.elig_out[j * na + k];
                *e = ko * *e + (1.0 - ko) * g[j] * hat * s.w_out[j * na + k];
            }
        }
        for j in 0..nf {
            s.pred_trace[j] = g[j] + c.upsilon * s.pred_trace[j];
            s.max_z[j] = s.max_z[j].max(z[j]);
        }
        s.p = dot(&g, &s.pred_w);
        s.g = g.clone();
        s.has_prev = true;
        s.action = best as i32;
        (best, r_int, g)
    }
}

fn close(a: &[f32], b: &[f32], tol: f32) -> Option<usize> {
    a.iter().zip(b).position(|(x, y)| {
        let ok = (x - y).abs() <= tol * (1.0 + x.abs().max(y.abs()));
        !ok // NaN compares as a difference
    })
}

fn run_side_by_side(cfg: NetworkConfig, seed: u64, steps: usize) {
    run_gen(
        cfg,
        seed,
        steps,
        &|d: &mut NoiseRng| d.unit(),
        &|d: &mut NoiseRng| if d.bernoulli(0.2) { -1.0 } else { 0.8 },
        true,
    )
}
fn run_gen(
    cfg: NetworkConfig,
    seed: u64,
    steps: usize,
    gin: &dyn Fn(&mut NoiseRng) -> f32,
    grw: &dyn Fn(&mut NoiseRng) -> f32,
    resync: bool,
) {
    let mut net = Network::new(cfg, seed).unwrap();
    let mut reference = Reference {
        c: cfg,
        s: net.state().clone(),
    };
    let mut rng_ref = net.rng().clone();
    let mut data = NoiseRng::seed_from_u64(seed ^ 0xABCD);
    for t in 0..steps {
        let input: Vec<f32> = (0..cfg.n_inputs).map(|_| gin(&mut data)).collect();
        let r = grw(&mut data);
        let (action, r_int, g) = reference.step(&mut rng_ref, &input, r);
        let rep = net.step(&input, Some(r)).unwrap();
        assert_eq!(rep.action, action, "action differs at step {t}");
        assert!(
            (rep.r_internal - r_int).abs() < 1e-5,
            "r_internal at step {t}"
        );
        assert_eq!(close(rep.g, &g, 1e-5), None, "g differs at step {t}");
        let (s, q) = (net.state(), &reference.s);
        for (name, a, b) in [
            ("w_in", &s.w_in, &q.w_in),
            ("w_out", &s.w_out, &q.w_out),
            ("elig_in", &s.elig_in, &q.elig_in),
            ("elig_out", &s.elig_out, &q.elig_out),
            ("pred_w", &s.pred_w, &q.pred_w),
            ("solid", &s.solid, &q.solid),
            ("max_z", &s.max_z, &q.max_z),
            ("pred_trace", &s.pred_trace, &q.pred_trace),
            ("g_state", &s.g, &q.g),
        ] {
            assert_eq!(close(a, b, 1e-5), None, "{name} differs at step {t}");
        }
        // Keep the reference on the optimised trajectory's exact values so that
        // rounding differences cannot compound over the run.
        assert!(
            (s.p - q.p).abs() <= 1e-5 * (1.0 + s.p.abs()),
            "p at {t}: {} vs {}",
            s.p,
            q.p
        );
        if resync {
            reference.s = net.state().clone();
        }
    }
}

#[test]
fn paper_network_matches_the_literal_spec_for_300_steps() {
    run_side_by_side(NetworkConfig::paper(), 3, 300);
}

#[test]
fn odd_sizes_and_wide_windows_match_the_literal_spec() {
    let mut c = NetworkConfig::with_sizes(7, 40, 3);
    c.neighborhood = 9;
    c.local_neighborhood = 6;
    c.noise_f = 0.2;
    c.p_in = 0.5;
    c.p_out = 0.7;
    c.scale = 2.5;
    c.tau = 3.0;
    run_side_by_side(c, 11, 300);
}

#[test]
fn a_field_of_three_blocks_and_eight_actions_matches_the_literal_spec() {
    // 130 features: two whole blocks of 64 and a partial one, which eq. 4's votes walk
    // block by block; 8 actions, the widest register-held votes.
    let mut c = NetworkConfig::with_sizes(22, 130, 8);
    c.p_out = 0.6;
    run_side_by_side(c, 12, 300);
}

fn cfg(ni: usize, nf: usize, na: usize) -> NetworkConfig {
    NetworkConfig::with_sizes(ni, nf, na)
}
#[test]
fn edge_a_field_of_one_unit() {
    let mut c = cfg(5, 1, 3);
    c.neighborhood = 0;
    c.local_neighborhood = 0;
    run_side_by_side(c, 1, 300);
}
#[test]
fn edge_no_competition() {
    let mut c = cfg(7, 30, 4);
    c.neighborhood = 0;
    c.local_neighborhood = 0;
    run_side_by_side(c, 2, 300);
}
#[test]
fn edge_empty_masks_get_one_connection() {
    let mut c = cfg(7, 30, 4);
    c.p_in = 0.0;
    c.p_out = 0.0;
    run_side_by_side(c, 3, 300);
}
#[test]
fn edge_full_input_mask() {
    let mut c = cfg(7, 30, 4);
    c.p_in = 1.0;
    run_side_by_side(c, 4, 300);
}
#[test]
fn edge_no_neighbours_and_no_eligibility_memory() {
    let mut c = cfg(7, 30, 4);
    c.gamma = 0.0;
    c.tau = 0.0;
    c.tau_out = 0.0;
    run_side_by_side(c, 5, 300);
}
#[test]
fn edge_non_integer_exponent_and_large_offset() {
    let mut c = cfg(7, 30, 4);
    c.scale = 0.3;
    c.offset = 0.5;
    run_side_by_side(c, 6, 300);
}
#[test]
fn edge_negative_inputs() {
    let c = cfg(7, 30, 4);
    run_gen(
        c,
        7,
        300,
        &|d| 4.0 * d.unit() - 2.0,
        &|d| if d.bernoulli(0.3) { -1.0 } else { 0.8 },
        true,
    );
}
#[test]
fn edge_zero_inputs() {
    let c = cfg(7, 30, 4);
    run_gen(
        c,
        8,
        300,
        &|_| 0.0,
        &|d| if d.bernoulli(0.3) { -1.0 } else { 0.8 },
        true,
    );
}
#[test]
fn edge_columns_that_sum_to_zero_are_reset() {
    let mut c = cfg(3, 20, 2);
    c.alpha = 50.0;
    c.alpha_out = 50.0;
    c.p_in = 0.3;
    c.accum_rate = 0.0;
    let before = RESETS.load(Ordering::Relaxed);
    run_gen(
        c,
        9,
        300,
        &|d| d.unit(),
        &|d| if d.bernoulli(0.5) { -5.0 } else { 3.0 },
        true,
    );
    assert!(
        RESETS.load(Ordering::Relaxed) > before,
        "no column summed to 0: the reset path was not exercised"
    );
}
#[test]
fn direct_punishment_reaches_eq_24_and_25_as_written() {
    // The `robust` preset's beta on the paper's network, and a large beta on a small
    // one; punishments and rewards as the collision teacher gives them.
    let mut c = NetworkConfig::paper();
    c.direct_punishment = 0.3;
    run_gen(
        c,
        12,
        400,
        &|d| d.unit(),
        &|d| if d.bernoulli(0.3) { -1.0 } else { 0.8 },
        true,
    );
    let mut c = cfg(7, 30, 4);
    c.direct_punishment = 2.0;
    run_gen(
        c,
        13,
        400,
        &|d| d.unit(),
        &|d| if d.bernoulli(0.3) { -1.0 } else { 0.8 },
        true,
    );
}
#[test]
fn edge_2000_paper_steps_without_resync() {
    run_gen(
        NetworkConfig::paper(),
        10,
        2000,
        &|d| d.unit(),
        &|d| if d.bernoulli(0.2) { -1.0 } else { 0.8 },
        false,
    );
}
#[test]
fn edge_2000_steps_without_resync_and_powf() {
    let mut c = cfg(7, 30, 4);
    c.scale = 2.5;
    run_gen(
        c,
        11,
        2000,
        &|d| d.unit(),
        &|d| if d.bernoulli(0.2) { -1.0 } else { 0.8 },
        false,
    );
}
