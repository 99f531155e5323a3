//! With the `serde` feature, the configuration and state round-trip through JSON
//! exactly, and a network rebuilt from them continues bit for bit.
#![cfg(feature = "serde")]

use rrl_core::{Network, NetworkConfig, NetworkState};

#[test]
fn config_state_and_generator_round_trip_through_json() {
    let mut net = Network::new(NetworkConfig::paper(), 9).unwrap();
    for t in 0..30 {
        net.step(&[(t % 5) as f32 / 5.0; 22], Some(0.8)).unwrap();
    }
    let cfg: NetworkConfig =
        serde_json::from_str(&serde_json::to_string(net.config()).unwrap()).unwrap();
    let state: NetworkState =
        serde_json::from_str(&serde_json::to_string(net.state()).unwrap()).unwrap();
    assert_eq!(&cfg, net.config());
    assert_eq!(&state, net.state());
    let (bytes, spare) = net.rng().to_state();
    let mut copy =
        Network::from_parts(cfg, state, rrl_core::NoiseRng::from_state(bytes, spare)).unwrap();
    for t in 0..30 {
        let x = [(t % 3) as f32 / 3.0; 22];
        assert_eq!(
            net.step(&x, Some(-1.0)).unwrap().action,
            copy.step(&x, Some(-1.0)).unwrap().action
        );
    }
    assert_eq!(net.state(), copy.state());
}

#[test]
fn unknown_config_fields_are_refused() {
    let text = serde_json::to_string(&NetworkConfig::paper())
        .unwrap()
        .replace("\"alpha\"", "\"alhpa\"");
    let err = serde_json::from_str::<NetworkConfig>(&text)
        .unwrap_err()
        .to_string();
    assert!(err.contains("alhpa"), "{err}");
}
