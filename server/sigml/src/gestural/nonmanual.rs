//! `sign_nonmanual` and its tiers.

use super::{Attrs, Result, error, no_children, put, put_flag};
use crate::document::{
    AttrValue, BodyMovement, ExtraMovement, EyeGaze, EyebrowMovement, EyelidMovement, FacialItem,
    HeadMovement, MouthGesture, MouthMetaType, MouthPicture, MouthingItem, Nonmanual, NoseMovement,
    ShoulderMovement, Tier, TierStep,
};
use crate::tree::Element;

/// An item of a tier: which elements it is read from and how it is written.
trait TierItem: Sized {
    /// The tier element.
    const TIER: &'static str;
    /// Its parallel-group element.
    const PAR: &'static str;
    /// Read `el` if it is one of this tier's item elements (`None` if it is not).
    fn read(el: &Element) -> Option<Result<Self>>;
    fn write(&self) -> Element;
}

/// Read an item element with one required coded attribute.
fn coded<T: AttrValue>(el: &Element, attr: &str) -> Result<T> {
    no_children(el)?;
    let mut a = Attrs::new(el);
    let v = a.required(attr)?;
    a.finish()?;
    Ok(v)
}

macro_rules! simple_item {
    ($ty:ty, $tier:literal, $par:literal, $item:literal, $attr:literal) => {
        impl TierItem for $ty {
            const TIER: &'static str = $tier;
            const PAR: &'static str = $par;
            fn read(el: &Element) -> Option<Result<Self>> {
                (el.name == $item).then(|| coded(el, $attr))
            }
            fn write(&self) -> Element {
                Element::new($item).with_attr($attr, self.code())
            }
        }
    };
}

simple_item!(
    ShoulderMovement,
    "shoulder_tier",
    "shoulder_par",
    "shoulder_movement",
    "movement"
);
simple_item!(
    BodyMovement,
    "body_tier",
    "body_par",
    "body_movement",
    "movement"
);
simple_item!(
    HeadMovement,
    "head_tier",
    "head_par",
    "head_movement",
    "movement"
);
simple_item!(EyeGaze, "eyegaze_tier", "eye_par", "eye_gaze", "direction");

impl TierItem for FacialItem {
    const TIER: &'static str = "facialexpr_tier";
    const PAR: &'static str = "facial_expr_par";
    fn read(el: &Element) -> Option<Result<Self>> {
        Some(match el.name.as_str() {
            "eye_brows" => coded::<EyebrowMovement>(el, "movement").map(FacialItem::Eyebrows),
            "eye_lids" => coded::<EyelidMovement>(el, "movement").map(FacialItem::Eyelids),
            "nose" => coded::<NoseMovement>(el, "movement").map(FacialItem::Nose),
            _ => return None,
        })
    }
    fn write(&self) -> Element {
        match self {
            FacialItem::Eyebrows(m) => Element::new("eye_brows").with_attr("movement", m.code()),
            FacialItem::Eyelids(m) => Element::new("eye_lids").with_attr("movement", m.code()),
            FacialItem::Nose(m) => Element::new("nose").with_attr("movement", m.code()),
        }
    }
}

impl TierItem for MouthingItem {
    const TIER: &'static str = "mouthing_tier";
    const PAR: &'static str = "mouthing_par";
    fn read(el: &Element) -> Option<Result<Self>> {
        Some(match el.name.as_str() {
            "mouth_gesture" => coded::<MouthGesture>(el, "movement").map(MouthingItem::Gesture),
            "mouth_meta" => coded::<MouthMetaType>(el, "mouthmetatype").map(MouthingItem::Meta),
            "mouth_picture" => (|| {
                no_children(el)?;
                let mut a = Attrs::new(el);
                let sampa = a
                    .string("picture")
                    .ok_or_else(|| error(el, "missing required attribute picture"))?;
                a.finish()?;
                Ok(MouthingItem::Picture(MouthPicture { sampa }))
            })(),
            _ => return None,
        })
    }
    fn write(&self) -> Element {
        match self {
            MouthingItem::Gesture(g) => {
                Element::new("mouth_gesture").with_attr("movement", g.code())
            }
            MouthingItem::Picture(p) => {
                Element::new("mouth_picture").with_attr("picture", p.sampa.clone())
            }
            MouthingItem::Meta(m) => {
                Element::new("mouth_meta").with_attr("mouthmetatype", m.code())
            }
        }
    }
}

impl TierItem for ExtraMovement {
    const TIER: &'static str = "extra_tier";
    const PAR: &'static str = "extra_par";
    fn read(el: &Element) -> Option<Result<Self>> {
        (el.name == "extra_movement").then(|| {
            no_children(el)?;
            let mut a = Attrs::new(el);
            let m = a
                .string("movement")
                .ok_or_else(|| error(el, "missing required attribute movement"))?;
            a.finish()?;
            Ok(ExtraMovement(m))
        })
    }
    fn write(&self) -> Element {
        Element::new("extra_movement").with_attr("movement", self.0.clone())
    }
}

fn read_tier<T: TierItem>(el: &Element) -> Result<Tier<T>> {
    let mut a = Attrs::new(el);
    let presynchronization = a.get("presynchronization")?;
    let postsynchronization = a.get("postsynchronization")?;
    let fitpicturetomanual = if T::TIER == "mouthing_tier" {
        a.flag("fitpicturetomanual")?
    } else {
        false
    };
    a.finish()?;
    let mut steps = Vec::new();
    let mut neutral = false;
    for c in &el.children {
        if c.name == "neutral" {
            no_children(c)?;
            Attrs::new(c).finish()?;
            neutral = true;
            continue;
        }
        let items = if c.name == T::PAR {
            Attrs::new(c).finish()?;
            let mut items = Vec::new();
            for i in &c.children {
                match T::read(i) {
                    Some(item) => items.push(item?),
                    None => return Err(error(i, format!("unexpected inside <{}>", T::PAR))),
                }
            }
            if items.is_empty() {
                return Err(error(c, "empty parallel group"));
            }
            items
        } else {
            match T::read(c) {
                Some(item) => vec![item?],
                None => return Err(error(c, format!("unexpected inside <{}>", T::TIER))),
            }
        };
        steps.push(TierStep {
            neutral_before: std::mem::take(&mut neutral),
            items,
        });
    }
    if steps.is_empty() {
        return Err(error(el, "tier without items"));
    }
    Ok(Tier {
        steps,
        presynchronization,
        postsynchronization,
        fitpicturetomanual,
    })
}

fn write_tier<T: TierItem>(tier: &Tier<T>) -> Element {
    let mut el = Element::new(T::TIER);
    put(&mut el, "presynchronization", &tier.presynchronization);
    put(&mut el, "postsynchronization", &tier.postsynchronization);
    put_flag(&mut el, "fitpicturetomanual", tier.fitpicturetomanual);
    for step in &tier.steps {
        if step.neutral_before {
            el.children.push(Element::new("neutral"));
        }
        match step.items.as_slice() {
            [one] => el.children.push(one.write()),
            items => {
                let mut par = Element::new(T::PAR);
                par.children = items.iter().map(T::write).collect();
                el.children.push(par);
            }
        }
    }
    el
}

fn set_once<T>(slot: &mut Option<T>, el: &Element, value: T) -> Result<()> {
    if slot.is_some() {
        return Err(error(el, "tier given twice"));
    }
    *slot = Some(value);
    Ok(())
}

/// Read `sign_nonmanual`.
pub(crate) fn read_nonmanual(el: &Element) -> Result<Nonmanual> {
    Attrs::new(el).finish()?;
    let mut n = Nonmanual::default();
    for c in &el.children {
        match c.name.as_str() {
            "shoulder_tier" => set_once(&mut n.shoulder, c, read_tier(c)?)?,
            "body_tier" => set_once(&mut n.body, c, read_tier(c)?)?,
            "head_tier" => set_once(&mut n.head, c, read_tier(c)?)?,
            "eyegaze_tier" => set_once(&mut n.eyegaze, c, read_tier(c)?)?,
            "facialexpr_tier" => set_once(&mut n.facialexpr, c, read_tier(c)?)?,
            "mouthing_tier" => set_once(&mut n.mouthing, c, read_tier(c)?)?,
            "extra_tier" => set_once(&mut n.extra, c, read_tier(c)?)?,
            _ => return Err(error(c, "unknown element in <sign_nonmanual>")),
        }
    }
    n.present_but_empty = n.is_empty();
    Ok(n)
}

/// Write `sign_nonmanual` (tiers in the fixed order).
pub(crate) fn write_nonmanual(n: &Nonmanual) -> Element {
    let mut el = Element::new("sign_nonmanual");
    el.children.extend(n.shoulder.as_ref().map(write_tier));
    el.children.extend(n.body.as_ref().map(write_tier));
    el.children.extend(n.head.as_ref().map(write_tier));
    el.children.extend(n.eyegaze.as_ref().map(write_tier));
    el.children.extend(n.facialexpr.as_ref().map(write_tier));
    el.children.extend(n.mouthing.as_ref().map(write_tier));
    el.children.extend(n.extra.as_ref().map(write_tier));
    el
}
