//! Which vector instructions the step runs with, chosen once at run time.
//!
//! The step is written once, in portable Rust. [`Kernel::run`] calls it inside a
//! function compiled for AVX2 or AVX-512 when the CPU has them, so the compiler
//! vectorises the same loops 8 or 16 lanes wide instead of SSE2's 4. Vectorising never
//! changes a result: Rust does not reassociate f32 sums or contract to fused
//! multiply-add (FMA is not enabled here), and every loop of the step runs along the
//! feature axis, so each lane does exactly the scalar operations in the scalar order.
//! Runs are therefore bit-identical whichever kernel is chosen (tested).
//!
//! With `std` the CPU is asked (`is_x86_feature_detected!`); without it the kernel is
//! the widest one the build enables statically (`-C target-feature`, `target-cpu`).
//! The `unsafe` here is calling a function compiled for features the CPU may lack,
//! which is sound only after the check (the crate doc lists every `unsafe` site).
#![allow(unsafe_code)]

/// The instruction set a step is compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kernel {
    /// The build's baseline (SSE2 on x86-64), and every other architecture.
    Portable,
    /// x86-64 with AVX2 (8 lanes), and the bit-manipulation sets every AVX2 CPU has
    /// (BMI1, BMI2, LZCNT, POPCNT: integer instructions only, used by the active list's
    /// bit counts; no float result depends on them).
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// x86-64 with AVX-512 F/BW/DQ/VL (16 lanes).
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl Kernel {
    /// The kernel to run: the widest this CPU (with `std`) or this build (without)
    /// supports, or, with `std`, a narrower one named by the environment variable
    /// `RRL_KERNEL` (`portable`, `avx2`, `avx512`; for benchmarks and bug reports). A
    /// kernel wider than the CPU supports is never chosen, whatever the variable says.
    pub(crate) fn detect() -> Self {
        let widest = Self::widest();
        #[cfg(feature = "std")]
        if let Some(name) = std::env::var_os("RRL_KERNEL") {
            let asked = match name.to_str() {
                Some("portable") => Some(Kernel::Portable),
                #[cfg(target_arch = "x86_64")]
                Some("avx2") => Some(Kernel::Avx2),
                #[cfg(target_arch = "x86_64")]
                Some("avx512") => Some(Kernel::Avx512),
                _ => None,
            };
            if let Some(k) = asked.filter(|k| k.width() <= widest.width()) {
                return k;
            }
        }
        widest
    }

    /// Whether this is the AVX-512 kernel (whose CPU has AVX-512 F).
    pub(crate) fn has_avx512(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        return self == Kernel::Avx512;
        #[cfg(not(target_arch = "x86_64"))]
        false
    }

    /// Whether this is the AVX2 kernel (whose CPU has AVX2; the AVX-512 kernel has
    /// passes of its own).
    pub(crate) fn has_avx2_only(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        return self == Kernel::Avx2;
        #[cfg(not(target_arch = "x86_64"))]
        false
    }

    /// Lanes of `f32` per vector register.
    #[cfg(any(feature = "std", test))]
    fn width(self) -> usize {
        match self {
            Kernel::Portable => 4,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => 8,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => 16,
        }
    }

    /// The widest kernel this CPU (with `std`) or this build (without) supports.
    fn widest() -> Self {
        // The AVX-512 kernel offers the AVX2 one too (`RRL_KERNEL=avx2`), so both need
        // what the AVX2 one is compiled for.
        #[cfg(all(target_arch = "x86_64", feature = "std"))]
        {
            let avx2 = std::is_x86_feature_detected!("avx2")
                && std::is_x86_feature_detected!("bmi1")
                && std::is_x86_feature_detected!("bmi2")
                && std::is_x86_feature_detected!("lzcnt")
                && std::is_x86_feature_detected!("popcnt");
            if avx2
                && std::is_x86_feature_detected!("avx512f")
                && std::is_x86_feature_detected!("avx512bw")
                && std::is_x86_feature_detected!("avx512dq")
                && std::is_x86_feature_detected!("avx512vl")
            {
                return Kernel::Avx512;
            }
            if avx2 {
                return Kernel::Avx2;
            }
        }
        #[cfg(all(target_arch = "x86_64", not(feature = "std")))]
        {
            let avx2 = cfg!(all(
                target_feature = "avx2",
                target_feature = "bmi1",
                target_feature = "bmi2",
                target_feature = "lzcnt",
                target_feature = "popcnt"
            ));
            if avx2
                && cfg!(all(
                    target_feature = "avx512f",
                    target_feature = "avx512bw",
                    target_feature = "avx512dq",
                    target_feature = "avx512vl"
                ))
            {
                return Kernel::Avx512;
            }
            if avx2 {
                return Kernel::Avx2;
            }
        }
        Kernel::Portable
    }

    /// Every kernel this CPU supports, narrowest first (for tests that compare them).
    #[cfg(test)]
    pub(crate) fn available() -> alloc::vec::Vec<Kernel> {
        let mut all = alloc::vec![Kernel::Portable];
        #[cfg(target_arch = "x86_64")]
        match Kernel::widest() {
            Kernel::Avx512 => all.extend([Kernel::Avx2, Kernel::Avx512]),
            Kernel::Avx2 => all.push(Kernel::Avx2),
            Kernel::Portable => {}
        }
        all
    }

    /// Run `body` compiled for this kernel's instruction set: `body.call` and all it
    /// inlines are vectorised for it.
    #[inline(always)]
    pub(crate) fn run<B: Body>(self, body: B) -> B::Output {
        match self {
            Kernel::Portable => body.call(),
            // SAFETY: `Avx2` is only constructed by `detect` after the CPU (or the build)
            // reported AVX2, BMI1, BMI2, LZCNT and POPCNT, so the instructions `avx2` is
            // compiled with exist.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => unsafe { avx2(body) },
            // SAFETY: as above, for AVX-512 F/BW/DQ/VL.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => unsafe { avx512(body) },
        }
    }
}

/// Work to run under a [`Kernel`]. Implementations mark `call` `#[inline(always)]`, so
/// that it is compiled into each kernel's copy (a closure would be compiled once).
pub(crate) trait Body {
    /// What the work returns.
    type Output;
    /// Do the work.
    fn call(self) -> Self::Output;
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,bmi1,bmi2,lzcnt,popcnt")]
fn avx2<B: Body>(body: B) -> B::Output {
    body.call()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512dq,avx512vl")]
fn avx512<B: Body>(body: B) -> B::Output {
    body.call()
}

#[cfg(test)]
mod tests {
    use super::Kernel;
    use crate::{Layout, Network, NetworkConfig, NetworkState, NoiseRng};

    fn bits(s: &NetworkState) -> alloc::vec::Vec<u32> {
        let mut v = alloc::vec::Vec::new();
        for a in [&s.w_in, &s.w_out, &s.elig_in, &s.elig_out, &s.max_z] {
            v.extend(a.iter().map(|x| x.to_bits()));
        }
        for a in [&s.pred_w, &s.pred_trace, &s.solid, &s.g] {
            v.extend(a.iter().map(|x| x.to_bits()));
        }
        v.extend([s.p.to_bits(), s.action as u32]);
        v
    }

    /// A run of `steps` with kernel `k`: every action and the final state's bits.
    fn run(
        cfg: NetworkConfig,
        k: Kernel,
        layout: Layout,
        steps: usize,
    ) -> (alloc::vec::Vec<usize>, alloc::vec::Vec<u32>) {
        let net = Network::new(cfg, 7).unwrap().with_kernel(k);
        let mut net = net.with_layout(layout);
        let mut data = NoiseRng::seed_from_u64(99);
        let mut actions = alloc::vec::Vec::new();
        for t in 0..steps {
            let x: alloc::vec::Vec<f32> = (0..cfg.n_inputs)
                .map(|i| {
                    if i < 2 {
                        f32::from(u8::from(data.bernoulli(0.2)))
                    } else {
                        2.0 * data.unit() - 0.5
                    }
                })
                .collect();
            let r = if data.bernoulli(0.2) { -1.0 } else { 0.8 };
            actions.push(net.step(&x, Some(r)).unwrap().action);
            actions.push(net.act(&x).unwrap().action);
            if t % 97 == 96 {
                net.reset_traces();
            }
            // A state set mid-run, with R̄ raised (M lowered) at every fifth feature:
            // the packed layout's copy of M in its order is rebuilt from it.
            if t == 150 {
                let mut s = net.state().clone();
                for r in s.solid.iter_mut().step_by(5) {
                    *r += 3.0;
                }
                net.set_state(s).unwrap();
            }
        }
        (actions, bits(net.state()))
    }

    /// Every kernel, with W and e in either layout (`synapses`), gives the bits of the
    /// portable kernel on dense blocks; 40 inputs take the packed layout's gathers
    /// (too many for AVX-512's register table), 7 and 22 its permutes.
    #[test]
    fn every_kernel_and_layout_gives_the_same_bits() {
        let mut odd = NetworkConfig::with_sizes(7, 37, 3);
        odd.scale = 2.5;
        odd.p_out = 0.6;
        let mut sparse = NetworkConfig::with_sizes(40, 90, 4);
        sparse.p_in = 0.1;
        for cfg in [
            NetworkConfig::paper(),
            NetworkConfig::with_sizes(22, 203, 6),
            odd,
            sparse,
        ] {
            let portable = run(cfg, Kernel::Portable, Layout::Dense, 400);
            for k in Kernel::available() {
                for layout in [Layout::Dense, Layout::Packed] {
                    let differs = run(cfg, k, layout, 400) != portable;
                    assert!(
                        !differs,
                        "{k:?} on {layout:?} differs from Portable on Dense"
                    );
                }
            }
        }
    }
}
