//! SUMO's vehicle classes: which ones there are, the lane permissions (`allow`/`disallow`)
//! they make, the WOMD object type of each, and SUMO's default box of each.

use crate::scene::input::object_type;

/// What a vehicle class is for the conversion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// A road motor vehicle (a lane that allows one is a driving lane; WOMD vehicle).
    Car,
    /// A moped: a WOMD vehicle, but a lane for bicycles and mopeds only is a bike lane.
    Moped,
    /// A bicycle or an e-scooter (WOMD cyclist; a lane for them is a bike lane).
    Bike,
    /// A pedestrian or a wheelchair (WOMD pedestrian; a lane for them alone is a sidewalk).
    Walker,
    /// Rail, water, air and cable vehicles and containers (WOMD other; not lanes).
    Other,
}

/// SUMO's vehicle classes (SUMO 1.29), each with its kind and its default length, width and
/// height (m), as SUMO itself reports them for a `vType` that gives only the class.
pub(crate) const CLASSES: [(&str, Kind, [f64; 3]); 33] = [
    ("private", Kind::Car, [5.0, 1.8, 1.5]),
    ("emergency", Kind::Car, [6.5, 2.16, 2.86]),
    ("authority", Kind::Car, [5.0, 1.8, 1.5]),
    ("army", Kind::Car, [5.0, 1.8, 1.5]),
    ("vip", Kind::Car, [5.0, 1.8, 1.5]),
    ("pedestrian", Kind::Walker, [0.215, 0.478, 1.719]),
    ("passenger", Kind::Car, [5.0, 1.8, 1.5]),
    ("hov", Kind::Car, [5.0, 1.8, 1.5]),
    ("taxi", Kind::Car, [5.0, 1.8, 1.5]),
    ("bus", Kind::Car, [12.0, 2.5, 3.4]),
    ("coach", Kind::Car, [14.0, 2.6, 4.0]),
    ("delivery", Kind::Car, [6.5, 2.16, 2.86]),
    ("truck", Kind::Car, [7.1, 2.4, 2.4]),
    ("trailer", Kind::Car, [16.5, 2.55, 4.0]),
    ("motorcycle", Kind::Car, [2.2, 0.9, 1.5]),
    ("moped", Kind::Moped, [2.1, 0.78, 1.7]),
    ("bicycle", Kind::Bike, [1.6, 0.65, 1.7]),
    ("evehicle", Kind::Car, [5.0, 1.8, 1.5]),
    ("tram", Kind::Other, [22.0, 2.4, 3.2]),
    ("rail_urban", Kind::Other, [109.5, 3.0, 3.6]),
    ("rail", Kind::Other, [135.0, 2.84, 3.75]),
    ("rail_electric", Kind::Other, [200.0, 2.95, 3.89]),
    ("rail_fast", Kind::Other, [200.0, 2.95, 3.89]),
    ("ship", Kind::Other, [17.0, 4.0, 4.0]),
    ("container", Kind::Other, [6.096, 2.438, 2.591]),
    ("cable_car", Kind::Other, [2.4, 1.5, 2.2]),
    ("subway", Kind::Other, [109.5, 3.0, 3.6]),
    ("aircraft", Kind::Other, [72.7, 79.8, 1.5]),
    ("wheelchair", Kind::Walker, [1.2, 0.72, 1.2]),
    ("scooter", Kind::Bike, [1.2, 0.5, 1.7]),
    ("drone", Kind::Other, [0.5, 0.5, 1.5]),
    ("custom1", Kind::Car, [5.0, 1.8, 1.5]),
    ("custom2", Kind::Car, [5.0, 1.8, 1.5]),
];

/// The index of class `name` in [`CLASSES`]; older SUMO names are read as their successors
/// (`public_transport` → bus, `public_emergency` → emergency, `public_authority` →
/// authority, `public_army` → army, `rail_slow` → rail_urban, `light_delivery` → delivery,
/// `heavy_delivery` → truck).
pub(crate) fn index(name: &str) -> Option<usize> {
    let name = match name {
        "public_transport" => "bus",
        "public_emergency" => "emergency",
        "public_authority" => "authority",
        "public_army" => "army",
        "rail_slow" => "rail_urban",
        "light_delivery" => "delivery",
        "heavy_delivery" => "truck",
        other => other,
    };
    CLASSES.iter().position(|(n, _, _)| *n == name)
}

/// The WOMD object type of vehicle class `name`: road motor vehicles → vehicle, bicycles and
/// e-scooters → cyclist, pedestrians and wheelchairs → pedestrian, the rest (rail, ships,
/// containers, ...) → other; `None` for a name that is not a SUMO class.
pub fn object_type_of(name: &str) -> Option<i32> {
    index(name).map(|i| match CLASSES[i].1 {
        Kind::Car | Kind::Moped => object_type::VEHICLE,
        Kind::Bike => object_type::CYCLIST,
        Kind::Walker => object_type::PEDESTRIAN,
        Kind::Other => object_type::OTHER,
    })
}

/// A set of vehicle classes (one bit per [`CLASSES`] entry).
pub(crate) type Classes = u64;

/// Every class.
pub(crate) const ALL: Classes = (1 << CLASSES.len()) - 1;

/// The classes a lane's `allow`/`disallow` attributes permit (neither: all). `all` and
/// `ignoring` (SUMO's special values) are understood; unknown names are returned as the second
/// value (and otherwise ignored).
pub(crate) fn permissions(allow: Option<&str>, disallow: Option<&str>) -> (Classes, Vec<String>) {
    let mut unknown = Vec::new();
    let mut parse = |list: &str| -> Classes {
        let mut set = 0;
        for token in list.split_whitespace() {
            match token {
                "all" => set = ALL,
                "ignoring" => {}
                t => match index(t) {
                    Some(i) => set |= 1 << i,
                    None => unknown.push(t.to_string()),
                },
            }
        }
        set
    };
    let set = match (allow, disallow) {
        (Some(a), _) => parse(a),
        (None, Some(d)) => ALL & !parse(d),
        (None, None) => ALL,
    };
    (set, unknown)
}

/// Whether `set` holds a class of `kind`.
pub(crate) fn has(set: Classes, kind: Kind) -> bool {
    CLASSES
        .iter()
        .enumerate()
        .any(|(i, c)| c.1 == kind && set & (1 << i) != 0)
}

/// Whether `set` holds class `name`.
pub(crate) fn has_class(set: Classes, name: &str) -> bool {
    index(name).is_some_and(|i| set & (1 << i) != 0)
}

/// SUMO's default box (length, width, height; m) of class `name` (the passenger car's for a
/// name that is not a class, as SUMO does).
pub(crate) fn default_box(name: &str) -> [f64; 3] {
    index(name).map_or(CLASSES[6].2, |i| CLASSES[i].2)
}
