//! What the benches share: the same inputs for every timing.

use rrl_core::NoiseRng;

/// 64 input vectors shaped like MODEL.md §2's coding: bumpers 0/1, Gaussian units in (0, 1].
pub fn inputs(n_in: usize) -> Vec<Vec<f32>> {
    let mut rng = NoiseRng::seed_from_u64(42);
    (0..64)
        .map(|_| {
            (0..n_in)
                .map(|i| {
                    if i < 2 {
                        f32::from(u8::from(rng.bernoulli(0.1)))
                    } else {
                        rng.unit()
                    }
                })
                .collect()
        })
        .collect()
}

/// One recorded closed-loop run (`benches/record_step_fixture.py`): the paper's
/// collision experiment, policy 3B, 2000 steps. Each step's coded inputs (MODEL.md §2,
/// `SensorCoding::default()`) and the reward given with them (`None` on the first).
#[allow(dead_code)] // not every bench replays it
pub struct Recorded {
    pub inputs: Vec<Vec<f32>>,
    pub rewards: Vec<Option<f32>>,
    /// The actions the recording network (`Network::new(paper, 0)`) chose.
    pub actions: Vec<u8>,
}

/// The fixture of [`Recorded`], decoded and coded.
#[allow(dead_code)] // not every bench replays it
pub fn recorded() -> Recorded {
    use rrl_core::coding::SensorCoding;
    let raw = include_bytes!("../data/collision_paper_2000.f32");
    let actions = include_bytes!("../data/collision_paper_2000.actions").to_vec();
    let vals: Vec<f32> = raw
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    let coding = SensorCoding::default();
    let (mut inputs, mut rewards) = (Vec::new(), Vec::new());
    for row in vals.chunks_exact(8) {
        let mut x = vec![0.0f32; coding.n_inputs()];
        let sonar = [row[2], row[3], row[4], row[5], row[6]];
        coding
            .encode(row[0] != 0.0, row[1] != 0.0, &sonar, &mut x)
            .expect("a valid reading");
        inputs.push(x);
        rewards.push((!row[7].is_nan()).then_some(row[7]));
    }
    assert_eq!(inputs.len(), actions.len());
    Recorded {
        inputs,
        rewards,
        actions,
    }
}
