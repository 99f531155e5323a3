//! Bindings of rrl-core, one file per module they bind: `config` (`NetworkConfig`),
//! `network` (`Network`, its step and checkpoints), `state` (`NetworkState` as arrays);
//! `inputs` reads what Python hands a step (the inputs and the reward).

pub(crate) mod config;
pub(crate) mod inputs;
pub(crate) mod network;
pub(crate) mod state;
