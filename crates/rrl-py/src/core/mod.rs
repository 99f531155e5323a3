//! Bindings of rrl-core, one file per module they bind: `config` (`NetworkConfig`),
//! `network` (`Network`, its step and checkpoints), `state` (`NetworkState` as arrays).

pub(crate) mod config;
pub(crate) mod network;
pub(crate) mod state;
