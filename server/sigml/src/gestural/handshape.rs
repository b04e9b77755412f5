//! `handconfig` and `split_handconfig`.

use super::{Attrs, Result, error, no_children, put, put_flag};
use crate::document::{HandConfig, HandConfigItem};
use crate::tree::Element;

/// Read a `handconfig` or `split_handconfig`.
pub(crate) fn read_hand_config_item(el: &Element) -> Result<HandConfigItem> {
    match el.name.as_str() {
        "handconfig" => Ok(HandConfigItem::Both(read_hand_config(el)?)),
        "split_handconfig" => {
            Attrs::new(el).finish()?;
            match el.children.as_slice() {
                [d, n] => Ok(HandConfigItem::Split {
                    dominant: read_hand_config(d)?,
                    nondominant: read_hand_config(n)?,
                }),
                _ => Err(error(
                    el,
                    format!(
                        "needs exactly two <handconfig>s (dominant, non-dominant), found {} children",
                        el.children.len()
                    ),
                )),
            }
        }
        _ => Err(error(el, "expected <handconfig> or <split_handconfig>")),
    }
}

pub(crate) fn write_hand_config_item(item: &HandConfigItem) -> Element {
    match item {
        HandConfigItem::Both(h) => write_hand_config(h),
        HandConfigItem::Split {
            dominant,
            nondominant,
        } => Element::new("split_handconfig")
            .with_child(write_hand_config(dominant))
            .with_child(write_hand_config(nondominant)),
    }
}

/// Read one `handconfig` element.
pub(crate) fn read_hand_config(el: &Element) -> Result<HandConfig> {
    if el.name != "handconfig" {
        return Err(error(el, "expected <handconfig>"));
    }
    no_children(el)?;
    let mut a = Attrs::new(el);
    let h = HandConfig {
        bodypart: a.get("bodypart")?,
        side: a.get("side")?,
        handshape: a.get("handshape")?,
        second_handshape: a.get("second_handshape")?,
        approx_shape: a.flag("approx_shape")?,
        splay: a.get("splay")?,
        mainbend: a.get("mainbend")?,
        second_mainbend: a.get("second_mainbend")?,
        thumbpos: a.get("thumbpos")?,
        second_thumbpos: a.get("second_thumbpos")?,
        ceeopening: a.get("ceeopening")?,
        second_ceeopening: a.get("second_ceeopening")?,
        specialfingers: a.get("specialfingers")?,
        exempteddigits: a.get("exempteddigits")?,
        bend: [
            a.get("bend1")?,
            a.get("bend2")?,
            a.get("bend3")?,
            a.get("bend4")?,
            a.get("bend5")?,
        ],
        contactpair: a.get("contactpair")?,
        contactkind: a.get("contactkind")?,
        second_contactpair: a.get("second_contactpair")?,
        second_contactkind: a.get("second_contactkind")?,
        thumbbetween: a.get("thumbbetween")?,
        thumbenclosed: a.flag("thumbenclosed")?,
        thumbcontact: a.get("thumbcontact")?,
        opposedfinger: a.get("opposedfinger")?,
        successivefingers: a.get("successivefingers")?,
        extfidir: a.get("extfidir")?,
        second_extfidir: a.get("second_extfidir")?,
        abs_extfidir: a.flag("abs_extfidir")?,
        rel_extfidir: a.flag("rel_extfidir")?,
        approx_extfidir: a.flag("approx_extfidir")?,
        palmor: a.get("palmor")?,
        second_palmor: a.get("second_palmor")?,
        abs_palmor: a.flag("abs_palmor")?,
        rel_palmor: a.flag("rel_palmor")?,
        approx_palmor: a.flag("approx_palmor")?,
    };
    a.finish()?;
    Ok(h)
}

/// Write one `handconfig` element, attributes in the DTD's processing order.
pub(crate) fn write_hand_config(h: &HandConfig) -> Element {
    let mut el = Element::new("handconfig");
    let e = &mut el;
    put(e, "bodypart", &h.bodypart);
    put(e, "side", &h.side);
    put(e, "handshape", &h.handshape);
    put(e, "second_handshape", &h.second_handshape);
    put_flag(e, "approx_shape", h.approx_shape);
    put(e, "splay", &h.splay);
    put(e, "mainbend", &h.mainbend);
    put(e, "second_mainbend", &h.second_mainbend);
    put(e, "thumbpos", &h.thumbpos);
    put(e, "second_thumbpos", &h.second_thumbpos);
    put(e, "ceeopening", &h.ceeopening);
    put(e, "second_ceeopening", &h.second_ceeopening);
    put(e, "specialfingers", &h.specialfingers);
    put(e, "exempteddigits", &h.exempteddigits);
    for (i, b) in h.bend.iter().enumerate() {
        put(e, &format!("bend{}", i + 1), b);
    }
    put(e, "contactpair", &h.contactpair);
    put(e, "contactkind", &h.contactkind);
    put(e, "second_contactpair", &h.second_contactpair);
    put(e, "second_contactkind", &h.second_contactkind);
    put(e, "thumbbetween", &h.thumbbetween);
    put_flag(e, "thumbenclosed", h.thumbenclosed);
    put(e, "thumbcontact", &h.thumbcontact);
    put(e, "opposedfinger", &h.opposedfinger);
    put(e, "successivefingers", &h.successivefingers);
    put(e, "extfidir", &h.extfidir);
    put(e, "second_extfidir", &h.second_extfidir);
    put_flag(e, "abs_extfidir", h.abs_extfidir);
    put_flag(e, "rel_extfidir", h.rel_extfidir);
    put_flag(e, "approx_extfidir", h.approx_extfidir);
    put(e, "palmor", &h.palmor);
    put(e, "second_palmor", &h.second_palmor);
    put_flag(e, "abs_palmor", h.abs_palmor);
    put_flag(e, "rel_palmor", h.rel_palmor);
    put_flag(e, "approx_palmor", h.approx_palmor);
    el
}
