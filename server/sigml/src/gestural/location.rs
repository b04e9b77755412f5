//! Locations: `location_bodyarm`, `location_hand`, `use_locname`, `split_location`,
//! `handconstellation`.

use super::{Attrs, Result, error, put, put_flag};
use crate::document::{
    BodyLocation, HandConstellation, HandLocation, LocName, Location, SimpleLocation,
};
use crate::tree::Element;

pub(crate) fn is_location(name: &str) -> bool {
    matches!(
        name,
        "location_bodyarm"
            | "location_hand"
            | "use_locname"
            | "split_location"
            | "handconstellation"
    )
}

/// Read any location element.
pub(crate) fn read_location(el: &Element) -> Result<Location> {
    match el.name.as_str() {
        "split_location" => {
            Attrs::new(el).finish()?;
            match el.children.as_slice() {
                [d, n] => Ok(Location::Split {
                    dominant: read_simple_location(d)?,
                    nondominant: read_simple_location(n)?,
                }),
                _ => Err(error(
                    el,
                    format!(
                        "needs exactly two locations (dominant, non-dominant), found {} children",
                        el.children.len()
                    ),
                )),
            }
        }
        "handconstellation" => read_constellation(el).map(Location::Constellation),
        _ => Ok(match read_simple_location(el)? {
            SimpleLocation::BodyArm(b) => Location::BodyArm(b),
            SimpleLocation::Hand(h) => Location::Hand(h),
            SimpleLocation::Named(n) => Location::Named(n),
        }),
    }
}

pub(crate) fn write_location(loc: &Location) -> Element {
    match loc {
        Location::BodyArm(b) => write_body(b),
        Location::Hand(h) => write_hand(h),
        Location::Named(n) => write_named(*n),
        Location::Split {
            dominant,
            nondominant,
        } => Element::new("split_location")
            .with_child(write_simple_location(dominant))
            .with_child(write_simple_location(nondominant)),
        Location::Constellation(c) => {
            let mut el = Element::new("handconstellation");
            put(&mut el, "contact", &c.contact);
            if let Some((d, n)) = &c.sites {
                el.children.push(write_hand(d));
                el.children.push(write_hand(n));
            }
            el.children.extend(c.location.as_ref().map(write_body));
            el
        }
    }
}

/// Read `location_bodyarm`, `location_hand` or `use_locname`.
pub(crate) fn read_simple_location(el: &Element) -> Result<SimpleLocation> {
    match el.name.as_str() {
        "location_bodyarm" => read_body(el).map(SimpleLocation::BodyArm),
        "location_hand" => read_hand(el).map(SimpleLocation::Hand),
        "use_locname" => {
            super::no_children(el)?;
            let mut a = Attrs::new(el);
            let n: LocName = a.required("use_locname")?;
            a.finish()?;
            Ok(SimpleLocation::Named(n))
        }
        _ => Err(error(
            el,
            "expected <location_bodyarm>, <location_hand> or <use_locname>",
        )),
    }
}

pub(crate) fn write_simple_location(loc: &SimpleLocation) -> Element {
    match loc {
        SimpleLocation::BodyArm(b) => write_body(b),
        SimpleLocation::Hand(h) => write_hand(h),
        SimpleLocation::Named(n) => write_named(*n),
    }
}

fn write_named(n: LocName) -> Element {
    Element::new("use_locname").with_attr("use_locname", n.code())
}

/// The optional single `location_hand` child (the contact site on the active hand).
fn hand_site_child(el: &Element) -> Result<Option<Box<HandLocation>>> {
    match el.children.as_slice() {
        [] => Ok(None),
        [c] if c.name == "location_hand" => Ok(Some(Box::new(read_hand(c)?))),
        [c, ..] if c.name != "location_hand" => Err(error(
            c,
            format!(
                "unexpected element inside <{}> (expected location_hand)",
                el.name
            ),
        )),
        _ => Err(error(
            el,
            "holds more than one <location_hand> (the contact site of the active hand)",
        )),
    }
}

fn read_body(el: &Element) -> Result<BodyLocation> {
    let mut a = Attrs::new(el);
    let b = BodyLocation {
        location: a.get("location")?,
        side: a.get("side")?,
        approx_location: a.flag("approx_location")?,
        second_location: a.get("second_location")?,
        second_side: a.get("second_side")?,
        approx_second_location: a.flag("approx_second_location")?,
        behind: a.flag("behind")?,
        contact: a.get("contact")?,
        def_locname: a.get("def_locname")?,
        hand_site: hand_site_child(el)?,
    };
    a.finish()?;
    Ok(b)
}

fn write_body(b: &BodyLocation) -> Element {
    let mut el = Element::new("location_bodyarm");
    let e = &mut el;
    put(e, "location", &b.location);
    put(e, "side", &b.side);
    put_flag(e, "approx_location", b.approx_location);
    put(e, "second_location", &b.second_location);
    put(e, "second_side", &b.second_side);
    put_flag(e, "approx_second_location", b.approx_second_location);
    put_flag(e, "behind", b.behind);
    put(e, "contact", &b.contact);
    put(e, "def_locname", &b.def_locname);
    el.children.extend(b.hand_site.as_deref().map(write_hand));
    el
}

fn read_hand(el: &Element) -> Result<HandLocation> {
    if el.name != "location_hand" {
        return Err(error(el, "expected <location_hand>"));
    }
    let mut a = Attrs::new(el);
    let h = HandLocation {
        location: a.get("location")?,
        side: a.get("side")?,
        digits: a.get("digits")?,
        approx_location: a.flag("approx_location")?,
        second_location: a.get("second_location")?,
        second_side: a.get("second_side")?,
        second_digits: a.get("second_digits")?,
        approx_second_location: a.flag("approx_second_location")?,
        contact: a.get("contact")?,
        def_locname: a.get("def_locname")?,
        hand_site: hand_site_child(el)?,
    };
    a.finish()?;
    Ok(h)
}

fn write_hand(h: &HandLocation) -> Element {
    let mut el = Element::new("location_hand");
    let e = &mut el;
    put(e, "location", &h.location);
    put(e, "side", &h.side);
    put(e, "digits", &h.digits);
    put_flag(e, "approx_location", h.approx_location);
    put(e, "second_location", &h.second_location);
    put(e, "second_side", &h.second_side);
    put(e, "second_digits", &h.second_digits);
    put_flag(e, "approx_second_location", h.approx_second_location);
    put(e, "contact", &h.contact);
    put(e, "def_locname", &h.def_locname);
    el.children.extend(h.hand_site.as_deref().map(write_hand));
    el
}

fn read_constellation(el: &Element) -> Result<HandConstellation> {
    let mut a = Attrs::new(el);
    let contact = a.get("contact")?;
    a.finish()?;
    let mut c = HandConstellation {
        contact,
        ..HandConstellation::default()
    };
    let kids = el.children.as_slice();
    let rest = match kids {
        [d, n, rest @ ..] if d.name == "location_hand" && n.name == "location_hand" => {
            c.sites = Some((read_hand(d)?, read_hand(n)?));
            rest
        }
        _ => kids,
    };
    match rest {
        [] => {}
        [b] if b.name == "location_bodyarm" => c.location = Some(read_body(b)?),
        [x, ..] => {
            return Err(error(
                x,
                "unexpected in <handconstellation> (expected a pair of location_hand, then an optional location_bodyarm)",
            ));
        }
    }
    Ok(c)
}
