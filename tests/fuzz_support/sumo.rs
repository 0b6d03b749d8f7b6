//! What the `sumo` fuzz target does with its input, shared by the `cargo fuzz` target
//! (`fuzz/fuzz_targets/sumo.rs`) and the stable replay in `tests/library/sumo.rs`. Any bytes are
//! accepted; `Ok` or `Err` is fine, a panic is the bug.
#![allow(dead_code)]

use jam::sources::sumo::scenarios::{CutOptions, cut_scenarios};
use jam::sources::sumo::{SumoMap, TlsStates, VehicleTypes, read_fcd_from};

/// The byte that separates the input's parts (XML holds no NUL, so the parts of a seed made of
/// real files are those files).
pub const SEPARATOR: u8 = 0;

/// The input's parts, in this order, split at [`SEPARATOR`]: a network, an FCD file, a TLS
/// state file and a route or additional file with vehicle types (a part not there is empty;
/// the last part keeps any further separators).
pub fn parts(data: &[u8]) -> [&[u8]; 4] {
    let mut split = data.splitn(4, |&b| b == SEPARATOR);
    std::array::from_fn(|_| split.next().unwrap_or_default())
}

/// The input joined from its parts (how the seeds are made).
pub fn join(parts: [&[u8]; 4]) -> Vec<u8> {
    parts.join(&SEPARATOR)
}

/// Every SUMO reader on its part: the network (what converts goes through the scene builder's
/// map index), the vehicle types, the TLS states and the FCD; the frames get the signals of
/// the TLS states (else of the network's programs) and are cut into scenarios on the network
/// (on an empty one when it did not read), whose first ones go through the scene builder.
pub fn sumo(data: &[u8]) {
    let [net, fcd, tls, types] = parts(data);
    let net = SumoMap::from_bytes(net, "fuzz.net.xml");
    if let Ok(net) = &net {
        let _ = jam::scene::SceneBuilder::new(&net.map.clone().into_scenario("fuzz"));
    }
    let types = VehicleTypes::from_bytes(types, "fuzz.add.xml").unwrap_or_default();
    let tls = TlsStates::from_bytes(tls, "fuzz.tls.xml").ok();
    let Ok(mut tracks) = read_fcd_from(fcd, &types, "fuzz.fcd.xml") else {
        return;
    };
    let net = net.unwrap_or_default();
    match &tls {
        Some(tls) => net.add_signals(&mut tracks.frames, tls),
        None => net.add_program_signals(&mut tracks.frames),
    }
    let options = CutOptions { stride_s: 1.0 };
    let Ok(cut) = cut_scenarios(&net, &tracks.frames, "fuzz", &options) else {
        return;
    };
    for s in cut.scenarios.iter().take(2) {
        if let [a, b] = s.input.tracks_to_predict[..]
            && let Ok(builder) = jam::scene::SceneBuilder::new(&s.input)
        {
            let pair = jam::scene::AgentPair {
                agents: [a, b],
                interest: true,
            };
            let _ = builder.scene(pair, jam::scene::PairMode::Test);
        }
    }
}
