//! Syntax tree → Gestural SiGML (sigml.md §6.4), producing the elements and attributes the
//! reference converter writes, except for its documented bugs (see `tests/conformance_hns.rs`).

mod handconfig;
mod location;
mod motion;

use super::symbols::Sym;
use super::syntax::*;
use crate::tree::Element;

/// The `sign_manual` element for the signs of one `hamnosys_manual`.
pub fn sign_manual(signs: &Signs) -> Element {
    match signs.0.as_slice() {
        [] => Element::new("sign_manual"),
        [one] => sign(one),
        many => {
            // A compound (top-level hamplus): one nested sign_manual per sign.
            let mut outer = Element::new("sign_manual");
            outer.children = many.iter().map(sign).collect();
            outer
        }
    }
}

fn sign(s: &Sign) -> Element {
    let mut el = Element::new("sign_manual");
    if let Some(sym) = s.symmetry {
        flag(&mut el, "both_hands", true);
        flag(&mut el, "lr_symm", sym.lr);
        flag(&mut el, "oi_symm", sym.oi);
        flag(&mut el, "ud_symm", sym.ud);
        flag(&mut el, "outofphase", sym.outofphase);
        flag(&mut el, "realspace", sym.nonipsi);
    }
    flag(&mut el, "nondominant", s.nondominant);
    flag(&mut el, "holdover", s.holdover);
    for nm in &s.nm_init {
        let mut c = Element::new("nonmanualconfig");
        c.children.push(location::bodypart(&nm.site));
        c.children.extend(motion::action1(&nm.action));
        el.children.push(c);
    }
    handconfig::config(&s.config, &mut el.children);
    for a in &s.actions {
        el.children.extend(motion::action(a));
    }
    el
}

/// Set a boolean attribute when it is true (false is the default and never written).
pub(crate) fn flag(el: &mut Element, name: &str, on: bool) {
    if on {
        el.set_attr(name, "true");
    }
}

/// The tag name of `sym` without `prefix` (`hamextfingerul` → `ul`).
pub(crate) fn suffix(sym: Sym, prefix: &str) -> &'static str {
    let tag = sym.tag();
    tag.strip_prefix(prefix).unwrap_or(tag)
}

pub(crate) fn size_name(s: Sym) -> &'static str {
    if s == Sym::Smallmod { "small" } else { "big" }
}

pub(crate) fn incrdecr_name(s: Sym) -> &'static str {
    if s == Sym::Increasing {
        "increasing"
    } else {
        "decreasing"
    }
}

pub(crate) fn digit_char(s: Sym) -> char {
    match s {
        Sym::Thumb => '1',
        Sym::Indexfinger => '2',
        Sym::Middlefinger => '3',
        Sym::Ringfinger => '4',
        _ => '5',
    }
}

pub(crate) fn digits(ds: &[Sym]) -> String {
    ds.iter().map(|&d| digit_char(d)).collect()
}
