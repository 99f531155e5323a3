//! The optimised step against a literal, slow transcription of SPEC 1.2 (naive windows,
//! division for normalisation, no flushing), run side by side on the same noise.
//! They agree to f32 rounding; the first divergence names the quantity.
#![allow(clippy::needless_range_loop)] // the reference indexes as the SPEC writes it

use rrl_core::{Network, NetworkConfig, NetworkState, NoiseRng};

/// SPEC 1.2 written out as plainly as possible, on a copy of the state.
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
            for j in 0..nf {
                let mut sum = 0.0f32;
                for i in 0..ni {
                    let w = &mut s.w_in[i * nf + j];
                    *w = (*w + c.alpha * rr * s.elig_in[i * nf + j] * m[j]).max(0.0);
                    sum += *w;
                }
                for i in 0..ni {
                    s.w_in[i * nf + j] = if sum != 0.0 {
                        s.w_in[i * nf + j] / sum
                    } else {
                        f32::NAN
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
                for k in 0..na {
                    s.w_out[j * na + k] = if sum != 0.0 {
                        s.w_out[j * na + k] / sum
                    } else {
                        f32::NAN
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
    a.iter()
        .zip(b)
        .position(|(x, y)| (x - y).abs() > tol * (1.0 + x.abs().max(y.abs())))
}

fn run_side_by_side(cfg: NetworkConfig, seed: u64, steps: usize) {
    let mut net = Network::new(cfg, seed).unwrap();
    let mut reference = Reference {
        c: cfg,
        s: net.state().clone(),
    };
    let mut rng_ref = net.rng().clone();
    let mut data = NoiseRng::seed_from_u64(seed ^ 0xABCD);
    for t in 0..steps {
        let input: Vec<f32> = (0..cfg.n_inputs).map(|_| data.unit()).collect();
        let r = if data.bernoulli(0.2) { -1.0 } else { 0.8 };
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
        ] {
            assert_eq!(close(a, b, 1e-5), None, "{name} differs at step {t}");
        }
        // Keep the reference on the optimised trajectory's exact values so that
        // rounding differences cannot compound over the run.
        reference.s = net.state().clone();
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
