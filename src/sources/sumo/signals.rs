//! Traffic-light states: SUMO's link-state characters → WOMD signal states, and SUMO's TLS
//! state output (`<tlsStates>`, written by the `SaveTLSStates` / `SaveTLSSwitchStates`
//! additionals) read as states over time.

use super::xml::{self, Step};
use crate::error::{Error, Result};
use crate::limits::{SUMO_MAX_TLS_STATES, check};
use crate::scene::input::signal_state;
use std::collections::BTreeMap;
use std::io::BufRead;
use std::path::Path;

/// The WOMD signal state of one character of a SUMO state string (one per link index):
///
/// | SUMO | meaning | WOMD |
/// |---|---|---|
/// | `G` | green, priority | `GO` (6) |
/// | `g` | green, yield to others (permissive) | `GO` (6) |
/// | `y` | yellow (amber) | `CAUTION` (5) |
/// | `r` | red | `STOP` (4) |
/// | `u` | red-yellow (green next) | `STOP` (4) |
/// | `s` | green right-turn arrow: stop, then go (US right on red) | `FLASHING_STOP` (7) |
/// | `o` | off, blinking: yield | `FLASHING_CAUTION` (8) |
/// | `O` | off, no signal (the link has priority) | `UNKNOWN` (0) |
///
/// SUMO does not tell an arrow from a full light, so the `ARROW_*` states are never given.
/// Any other character is `None`.
pub fn signal_state_of(c: char) -> Option<i32> {
    Some(match c {
        'G' | 'g' => signal_state::GO,
        'y' => signal_state::CAUTION,
        'r' | 'u' => signal_state::STOP,
        's' => signal_state::FLASHING_STOP,
        'o' => signal_state::FLASHING_CAUTION,
        'O' => signal_state::UNKNOWN,
        _ => return None,
    })
}

/// The states of every traffic light over time, as SUMO's TLS state output records them: each
/// light's state string from each recorded time until the next.
///
/// ```xml
/// <tlsStates>
///     <tlsState time="0.00" id="C" programID="0" phase="0" state="rrrGGGgrrr"/>
/// </tlsStates>
/// ```
///
/// Both outputs read the same: `SaveTLSStates` writes every step, `SaveTLSSwitchStates` only
/// the switches.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TlsStates {
    /// Light id → (time in s, state string), in time order.
    pub by_light: BTreeMap<String, Vec<(f64, String)>>,
}

impl TlsStates {
    /// Reads a TLS state file.
    pub fn read(path: impl AsRef<Path>) -> Result<Self> {
        let (input, name) = xml::open(path.as_ref())?;
        Self::from_reader(input, &name)
    }

    /// Reads TLS states from `bytes` (`name` names them in messages).
    pub fn from_bytes(bytes: &[u8], name: &str) -> Result<Self> {
        Self::from_reader(bytes, name)
    }

    /// Reads TLS states from a stream. A state whose time is before the light's previous one
    /// is an error (SUMO writes them in time order), and so are a non-finite time and a state
    /// string with a character that is not a SUMO signal state ([`signal_state_of`]).
    pub fn from_reader(input: impl BufRead, name: &str) -> Result<Self> {
        let mut out = TlsStates::default();
        let mut count = 0u64;
        xml::walk(
            input,
            name,
            &["tlsStates"],
            "a SUMO TLS state file",
            |step| {
                let Step::Start(e, 2) = step else {
                    return Ok(());
                };
                if e.name != "tlsState" {
                    return Ok(());
                }
                count += 1;
                check(
                    "SUMO_MAX_TLS_STATES",
                    SUMO_MAX_TLS_STATES,
                    "tlsState entries",
                    name,
                    count,
                )?;
                let id = e
                    .get("id")
                    .ok_or_else(|| Error::format(name, "a <tlsState> has no id"))?;
                let item = format!("tlsState of {id}");
                let time = xml::required(e, "time", &item, name)?;
                let state = e
                    .get("state")
                    .ok_or_else(|| Error::format(name, format!("{item} at {time} s: no state")))?;
                super::net::check_state(state, &format!("{item} at {time} s"), name)?;
                let states = out.by_light.entry(id.to_string()).or_default();
                if let Some(&(last, _)) = states.last()
                    && time < last
                {
                    return Err(Error::format(
                        name,
                        format!("{item}: time {time} s comes after {last} s (out of order)"),
                    ));
                }
                states.push((time, state.to_string()));
                Ok(())
            },
        )?;
        Ok(out)
    }

    /// The state string of light `id` at `time` (s): the last one recorded at or before it
    /// (within 1 ms), or none before the first.
    pub fn state_at(&self, id: &str, time: f64) -> Option<&str> {
        let states = self.by_light.get(id)?;
        let i = states.partition_point(|(t, _)| *t <= time + 1e-3);
        i.checked_sub(1).map(|i| states[i].1.as_str())
    }
}
