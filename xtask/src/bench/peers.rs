//! The Python peers in `peers/`: run them when `python3` can import what they
//! need, say plainly which are missing, and parse the JSON line each prints.

use std::path::Path;
use std::process::Command;

use serde_json::Value;

/// One peer program and the Python modules it needs.
pub(crate) struct Peer {
    pub(crate) script: &'static str,
    pub(crate) modules: &'static [&'static str],
    pub(crate) pip: &'static str,
}

/// The peers, by what they measure.
pub(crate) const NUMPY_MC: Peer = Peer { script: "mc_numpy.py", modules: &["numpy"], pip: "numpy" };
pub(crate) const CASADI_MINTIME: Peer = Peer { script: "mintime_casadi.py", modules: &["casadi"], pip: "casadi" };
pub(crate) const SCIPY_CARE: Peer = Peer { script: "care_scipy.py", modules: &["numpy", "scipy"], pip: "numpy scipy" };

/// Whether `python3` imports every module of `peer`.
fn available(peer: &Peer) -> bool {
    let code = format!("import {}", peer.modules.join(", "));
    Command::new("python3").args(["-c", &code]).output().map(|o| o.status.success()).unwrap_or(false)
}

/// Runs `peer` with `args`; `None` (with a message) when it is missing or fails.
pub(crate) fn run(root: &Path, peer: &Peer, args: &[&str]) -> Option<Value> {
    if !available(peer) {
        eprintln!(
            "bench: peer {} skipped: python3 cannot import {} (install with `pip install {}`)",
            peer.script,
            peer.modules.join(", "),
            peer.pip
        );
        return None;
    }
    let output = Command::new("python3").arg(root.join("peers").join(peer.script)).args(args).output().ok()?;
    if !output.status.success() {
        eprintln!("bench: peer {} failed: {}", peer.script, String::from_utf8_lossy(&output.stderr).trim());
        return None;
    }
    let text = String::from_utf8_lossy(&output.stdout);
    match text.lines().rev().find_map(|l| serde_json::from_str::<Value>(l).ok()) {
        Some(v) => Some(v),
        None => {
            eprintln!("bench: peer {} printed no JSON", peer.script);
            None
        }
    }
}
