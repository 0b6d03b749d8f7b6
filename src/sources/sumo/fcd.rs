//! SUMO's floating-car data (`--fcd-output`) → [`Frame`]s, with the vehicle types of route
//! and additional files for the classes and boxes.

use super::vclass;
use super::xml::{self, Element, Step};
use crate::error::{Error, Result};
use crate::limits::{
    SUMO_MAX_FCD_ROWS, SUMO_MAX_TIMESTEP_OBJECTS, SUMO_MAX_TIMESTEPS, SUMO_MAX_VTYPES, check,
};
use crate::scene::input::object_type;
use crate::scene::{Frame, Object, STEP_SECONDS};
use std::collections::{BTreeMap, HashMap, HashSet};
use std::io::BufRead;
use std::path::Path;

/// A vehicle type: its class and box.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleType {
    /// `vClass` (SUMO's default `passenger` when the type gives none).
    pub v_class: String,
    /// Length (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
    /// Height (m).
    pub height: f64,
}

impl VehicleType {
    /// A type of class `v_class` with SUMO's default box for it.
    pub fn of_class(v_class: &str) -> Self {
        let [length, width, height] = vclass::default_box(v_class);
        VehicleType {
            v_class: v_class.to_string(),
            length,
            width,
            height,
        }
    }
}

/// The vehicle types an FCD file's `type` attributes name: those read from route and
/// additional files (`<vType id vClass length width height>`, also inside
/// `<vTypeDistribution>`), then SUMO's built-in ones (`DEFAULT_VEHTYPE` passenger,
/// `DEFAULT_PEDTYPE` pedestrian, `DEFAULT_BIKETYPE` bicycle, `DEFAULT_TAXITYPE` taxi,
/// `DEFAULT_RAILTYPE` rail, `DEFAULT_CONTAINERTYPE` container). A size a type does not give is
/// SUMO's default for its class.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VehicleTypes {
    /// Type id → type, as read.
    pub types: HashMap<String, VehicleType>,
    /// What did not read cleanly (an unknown class, a repeated id).
    pub warnings: Vec<String>,
}

/// SUMO's built-in vehicle types and their classes.
const BUILT_IN: [(&str, &str); 6] = [
    ("DEFAULT_VEHTYPE", "passenger"),
    ("DEFAULT_PEDTYPE", "pedestrian"),
    ("DEFAULT_BIKETYPE", "bicycle"),
    ("DEFAULT_TAXITYPE", "taxi"),
    ("DEFAULT_RAILTYPE", "rail"),
    ("DEFAULT_CONTAINERTYPE", "container"),
];

impl VehicleTypes {
    /// The `<vType>`s of route or additional files (any root element).
    pub fn read<P: AsRef<Path>>(paths: &[P]) -> Result<Self> {
        let mut out = VehicleTypes::default();
        for path in paths {
            let (input, name) = xml::open(path.as_ref())?;
            out.add(input, &name)?;
        }
        Ok(out)
    }

    /// The `<vType>`s of one file's text (`name` names it in messages).
    pub fn from_bytes(bytes: &[u8], name: &str) -> Result<Self> {
        let mut out = VehicleTypes::default();
        out.add(bytes, name)?;
        Ok(out)
    }

    /// Adds the `<vType>`s of a stream. A negative or non-finite size is an error naming the
    /// type; an unknown vClass is kept (objects of the type become WOMD "other") with a
    /// warning; a repeated id replaces the earlier type, with a warning.
    pub fn add(&mut self, input: impl BufRead, name: &str) -> Result<()> {
        let roots = ["routes", "additional"];
        xml::walk(
            input,
            name,
            &roots,
            "a SUMO route or additional file",
            |step| {
                let Step::Start(e, _) = step else {
                    return Ok(());
                };
                if e.name != "vType" {
                    return Ok(());
                }
                check(
                    "SUMO_MAX_VTYPES",
                    SUMO_MAX_VTYPES,
                    "vTypes",
                    name,
                    self.types.len() as u64 + 1,
                )?;
                let id = e
                    .get("id")
                    .ok_or_else(|| Error::format(name, "a <vType> has no id"))?;
                let item = format!("vType {id}");
                let v_class = e.get("vClass").unwrap_or("passenger");
                if vclass::index(v_class).is_none() {
                    self.warnings.push(format!(
                    "{name}: {item}: unknown vClass `{v_class}`; its objects are WOMD type other"
                ));
                }
                let mut t = VehicleType::of_class(v_class);
                let dim = |key: &str| xml::size(e, key, &item, name);
                if let Some(v) = dim("length")? {
                    t.length = v;
                }
                if let Some(v) = dim("width")? {
                    t.width = v;
                }
                if let Some(v) = dim("height")? {
                    t.height = v;
                }
                if self.types.insert(id.to_string(), t).is_some() {
                    self.warnings.push(format!(
                        "{name}: {item} is defined twice; the later one is used"
                    ));
                }
                Ok(())
            },
        )
    }

    /// Type `id`: a read one, else a built-in one.
    pub fn get(&self, id: &str) -> Option<VehicleType> {
        self.types.get(id).cloned().or_else(|| {
            BUILT_IN
                .iter()
                .find(|(t, _)| *t == id)
                .map(|(_, c)| VehicleType::of_class(c))
        })
    }
}

/// What a track of an FCD file was in SUMO.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SumoObject {
    /// A `<vehicle>` (its SUMO id).
    Vehicle(String),
    /// A `<person>` (its SUMO id; persons and vehicles have separate ids in SUMO).
    Person(String),
}

/// An FCD file read into frames.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SumoTracks {
    /// One frame per `<timestep>`, in time order (with no signals: see
    /// [`super::SumoMap::add_signals`]).
    pub frames: Vec<Frame>,
    /// Track id `k + 1` is `objects[k]`: ids are given in order of first appearance.
    pub objects: Vec<SumoObject>,
    /// What did not read cleanly (an undefined type, timesteps not 0.1 s apart, ...).
    pub warnings: Vec<String>,
    /// Rows deliberately left out, counted by reason (containers, persons riding a vehicle).
    pub skipped: BTreeMap<String, usize>,
}

impl SumoTracks {
    /// The track id of SUMO object `object`, if it is in the file.
    pub fn id_of(&self, object: &SumoObject) -> Option<i64> {
        self.objects
            .iter()
            .position(|o| o == object)
            .map(|k| k as i64 + 1)
    }
}

/// SUMO's heading convention → jam's: SUMO's `angle` is in degrees clockwise from north (+y);
/// the heading is in radians counter-clockwise from +x: `π/2 − angle·π/180`, wrapped to
/// (−π, π].
pub fn heading_of_angle(angle_deg: f64) -> f64 {
    let h = std::f64::consts::FRAC_PI_2 - angle_deg.to_radians();
    let tau = std::f64::consts::TAU;
    let w = h - tau * (h / tau).round();
    if w <= -std::f64::consts::PI {
        w + tau
    } else {
        w
    }
}

/// Reads the FCD file `path` (see [`read_fcd_from`]).
pub fn read_fcd(path: impl AsRef<Path>, types: &VehicleTypes) -> Result<SumoTracks> {
    let (input, name) = xml::open(path.as_ref())?;
    read_fcd_from(input, types, &name)
}

/// Reads FCD (`<fcd-export><timestep time><vehicle|person id x y angle type speed …/>`) from a
/// stream (`name` names it in messages), one [`Frame`] per timestep:
///
/// - **Position**: a vehicle's FCD position is its front bumper; the box centre is
///   `position − (length/2)·(cos h, sin h)`, for persons and bicycles alike; z is the `z`
///   attribute (0 without). Coordinates are the network's (`x`/`y`; `--fcd-output.geo` is not
///   supported).
/// - **Heading**: [`heading_of_angle`]; **velocity**: `speed` along the heading.
/// - **Type**: a vehicle's class is its `type`'s (`types`); an undefined type is a passenger
///   car (SUMO's default) with a warning. Persons are pedestrians whatever their type (their
///   type gives their box), persons riding a vehicle (`vehicle` attribute) and containers are
///   left out. Boxes are the types' (SUMO's defaults for the class when unset).
///
/// A timestep whose time is not after the previous one is an error, and so are a missing or
/// non-finite `x`, `y`, `angle` or `speed` and an object twice in one timestep; timesteps off
/// a 0.1 s grid, or never 0.1 s apart, are kept, with a warning (run SUMO with
/// `--step-length 0.1`).
pub fn read_fcd_from(input: impl BufRead, types: &VehicleTypes, name: &str) -> Result<SumoTracks> {
    let mut r = FcdReader {
        types,
        name,
        out: SumoTracks::default(),
        ids: HashMap::new(),
        unknown_types: HashSet::new(),
        rows: 0,
        in_step: HashSet::new(),
        warned_step: false,
        min_step: f64::INFINITY,
    };
    xml::walk(input, name, &["fcd-export"], "a SUMO FCD file", |step| {
        let Step::Start(e, depth) = step else {
            return Ok(());
        };
        match (e.name.as_str(), depth) {
            ("timestep", 2) => r.timestep(e),
            ("vehicle" | "person", 3) => r.row(e),
            ("container", 3) => {
                r.skip("containers");
                Ok(())
            }
            _ => Ok(()),
        }
    })?;
    r.warn_coarse_steps();
    Ok(r.out)
}

/// The state of an FCD file being read.
struct FcdReader<'a> {
    types: &'a VehicleTypes,
    name: &'a str,
    out: SumoTracks,
    ids: HashMap<SumoObject, i64>,
    /// Undefined types already warned of.
    unknown_types: HashSet<String>,
    rows: u64,
    /// The track ids of the current timestep.
    in_step: HashSet<i64>,
    /// Whether a step off the 0.1 s grid was warned of.
    warned_step: bool,
    min_step: f64,
}

impl FcdReader<'_> {
    fn skip(&mut self, reason: &str) {
        *self.out.skipped.entry(reason.into()).or_default() += 1;
    }

    /// A `<timestep>`: a new frame, after the previous one in time.
    fn timestep(&mut self, e: &Element) -> Result<()> {
        let name = self.name;
        check(
            "SUMO_MAX_TIMESTEPS",
            SUMO_MAX_TIMESTEPS,
            "timesteps",
            name,
            self.out.frames.len() as u64 + 1,
        )?;
        let time = xml::required(e, "time", &"timestep", name)?;
        if let Some(last) = self.out.frames.last().map(|f| f.time) {
            if time <= last {
                return Err(Error::format(
                    name,
                    format!(
                        "timestep {time} s is not after the previous timestep {last} s \
                         (timesteps must be in time order)"
                    ),
                ));
            }
            self.min_step = self.min_step.min(time - last);
            let steps = (time - last) / STEP_SECONDS;
            if !self.warned_step && (steps - steps.round()).abs() > 0.01 {
                self.warned_step = true;
                self.out.warnings.push(format!(
                    "timestep {time} s is {:.3} s after the previous one, not a multiple of \
                     0.1 s: jam's sessions run at 10 Hz (run SUMO with --step-length 0.1 or \
                     --device.fcd.period 0.1)",
                    time - last
                ));
            }
        }
        self.in_step.clear();
        self.out.frames.push(Frame {
            time,
            objects: Vec::new(),
            signals: Vec::new(),
        });
        Ok(())
    }

    /// A `<vehicle>` or `<person>` row of the current timestep (none before the first).
    fn row(&mut self, e: &Element) -> Result<()> {
        let name = self.name;
        let Some(time) = self.out.frames.last().map(|f| f.time) else {
            return Ok(());
        };
        let person = e.name == "person";
        let sumo_id = e
            .get("id")
            .ok_or_else(|| Error::format(name, format!("a <{}> at {time} s has no id", e.name)))?;
        if person && e.get("vehicle").is_some() {
            self.skip("persons riding a vehicle");
            return Ok(());
        }
        self.rows += 1;
        check(
            "SUMO_MAX_FCD_ROWS",
            SUMO_MAX_FCD_ROWS,
            "rows",
            name,
            self.rows,
        )?;
        let count = self.out.frames.last().map_or(0, |f| f.objects.len());
        check(
            "SUMO_MAX_TIMESTEP_OBJECTS",
            SUMO_MAX_TIMESTEP_OBJECTS,
            "objects",
            format_args!("{name}: timestep {time} s"),
            count as u64 + 1,
        )?;
        let key = if person {
            SumoObject::Person(sumo_id.to_string())
        } else {
            SumoObject::Vehicle(sumo_id.to_string())
        };
        let item = format!("{} {sumo_id} at {time} s", e.name);
        let object = object(
            e,
            person,
            self.types,
            &mut self.unknown_types,
            &mut self.out.warnings,
            &item,
            name,
        )?;
        let objects = &mut self.out.objects;
        let id = *self.ids.entry(key.clone()).or_insert_with(|| {
            objects.push(key);
            objects.len() as i64
        });
        if !self.in_step.insert(id) {
            return Err(Error::format(
                name,
                format!("{item}: appears twice in the timestep"),
            ));
        }
        if let Some(frame) = self.out.frames.last_mut() {
            frame.objects.push(Object { id, ..object });
        }
        Ok(())
    }

    /// Warns when no two timesteps are 0.1 s apart (unless a step off the grid was warned of).
    fn warn_coarse_steps(&mut self) {
        let min_step = self.min_step;
        if !self.warned_step && min_step > STEP_SECONDS + 1e-3 && min_step.is_finite() {
            self.out.warnings.push(format!(
                "timesteps are at least {min_step:.3} s apart: jam's sessions run at 10 Hz \
                 (run SUMO with --step-length 0.1 or --device.fcd.period 0.1)"
            ));
        }
    }
}

/// One FCD row as an object (id 0: the caller numbers it).
fn object(
    e: &Element,
    person: bool,
    types: &VehicleTypes,
    unknown_types: &mut HashSet<String>,
    warnings: &mut Vec<String>,
    item: &str,
    name: &str,
) -> Result<Object> {
    let item_ref: &dyn std::fmt::Display = &item;
    let need = |key: &str| -> Result<f64> {
        xml::number(e, key, item_ref, name)?.ok_or_else(|| {
            Error::format(
                name,
                format!(
                    "{item}: no {key} attribute (jam needs x, y, angle and speed, FCD's \
                     defaults)"
                ),
            )
        })
    };
    let (x, y, angle, speed) = (need("x")?, need("y")?, need("angle")?, need("speed")?);
    let z = xml::number(e, "z", item_ref, name)?.unwrap_or(0.0);
    let default = if person {
        "DEFAULT_PEDTYPE"
    } else {
        "DEFAULT_VEHTYPE"
    };
    let type_id = e.get("type").unwrap_or(default);
    let vtype = types.get(type_id).unwrap_or_else(|| {
        if unknown_types.insert(type_id.to_string()) {
            warnings.push(format!(
                "{item}: vehicle type `{type_id}` is not defined (give the route or additional \
                 file that defines it); taken as SUMO's default {}",
                if person {
                    "pedestrian"
                } else {
                    "passenger car"
                }
            ));
        }
        VehicleType::of_class(if person { "pedestrian" } else { "passenger" })
    });
    let kind = if person {
        object_type::PEDESTRIAN
    } else {
        vclass::object_type_of(&vtype.v_class).unwrap_or(object_type::OTHER)
    };
    let h = heading_of_angle(angle);
    let (c, s) = (h.cos(), h.sin());
    let half = vtype.length / 2.0;
    let o = Object {
        id: 0,
        object_type: kind,
        x: x - half * c,
        y: y - half * s,
        z,
        heading: h as f32,
        vx: (speed * c) as f32,
        vy: (speed * s) as f32,
        length: vtype.length as f32,
        width: vtype.width as f32,
        height: vtype.height as f32,
    };
    // Finite in the file, but past f32's range (or the box centre past f64's).
    let values = [
        ("x", o.x.is_finite()),
        ("y", o.y.is_finite()),
        ("velocity (speed)", o.vx.is_finite() && o.vy.is_finite()),
        ("length", o.length.is_finite()),
        ("width", o.width.is_finite()),
        ("height", o.height.is_finite()),
    ];
    if let Some((field, _)) = values.iter().find(|v| !v.1) {
        return Err(Error::format(
            name,
            format!("{item}: its {field} is not finite in jam's precision (f32 sizes and speeds)"),
        ));
    }
    Ok(o)
}
