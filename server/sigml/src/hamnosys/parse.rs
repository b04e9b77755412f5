//! Recursive-descent parser for the HamNoSys 4 grammar of sigml.md §6.2.
//!
//! The reference parser (ANTLR) chooses between alternatives with syntactic predicates: the
//! first alternative that fits wins. This parser does the same — ordered choice with
//! backtracking — plus the few look-aheads of §6.4.6 (a digit followed by a bending is a
//! per-digit bending, not a finger of the finger list, ...). On failure it reports the furthest
//! token any alternative reached and what the alternatives expected there.

use super::symbols::Sym;
use super::syntax::*;

/// Why a token sequence is not a HamNoSys 4 sign: the token index and what was expected there.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntaxError {
    pub index: usize,
    pub expected: Vec<String>,
    /// The motions are bracketed more deeply than [`MAX_NESTING`] allows.
    pub too_deep: bool,
}

/// Deepest nesting of motion rules accepted (about a third of it in brackets; real signs
/// use three or four). Keeps hostile input from exhausting the stack.
pub const MAX_NESTING: usize = 48;

/// Parse the symbols of one `hamnosys_manual` (or string) into signs.
pub fn parse(tokens: &[Sym]) -> Result<Signs, SyntaxError> {
    let mut p = Parser {
        t: tokens,
        i: 0,
        furthest: 0,
        expected: Vec::new(),
        depth: 0,
        too_deep: None,
    };
    let mut signs = Vec::new();
    if p.at_end() {
        return Ok(Signs(signs));
    }
    loop {
        match p.sign() {
            Some(s) => signs.push(s),
            None => return Err(p.error()),
        }
        if p.at_end() {
            return Ok(Signs(signs));
        }
        if !p.eat(Sym::Plus) {
            p.fail("the end of the sign");
            return Err(p.error());
        }
    }
}

struct Parser<'a> {
    t: &'a [Sym],
    i: usize,
    furthest: usize,
    expected: Vec<&'static str>,
    depth: usize,
    /// Where the nesting limit was hit.
    too_deep: Option<usize>,
}

/// Run `f`; on failure put the cursor back where it was.
macro_rules! attempt {
    ($p:ident, $body:expr) => {{
        let save = $p.i;
        // The closure lets `return None` inside the body leave just this attempt.
        #[allow(clippy::redundant_closure_call)]
        let r = (|| $body)();
        if r.is_none() {
            $p.i = save;
        }
        r
    }};
}

impl<'a> Parser<'a> {
    fn error(&self) -> SyntaxError {
        if let Some(index) = self.too_deep {
            return SyntaxError {
                index,
                expected: Vec::new(),
                too_deep: true,
            };
        }
        SyntaxError {
            index: self.furthest,
            expected: self.expected.iter().map(|s| s.to_string()).collect(),
            too_deep: false,
        }
    }

    /// Run a recursive motion rule one level deeper, refusing beyond [`MAX_NESTING`].
    fn nested<T>(&mut self, rule: fn(&mut Self) -> Option<T>) -> Option<T> {
        if self.too_deep.is_some() {
            return None;
        }
        if self.depth >= MAX_NESTING {
            self.too_deep = Some(self.i);
            return None;
        }
        self.depth += 1;
        let r = rule(self);
        self.depth -= 1;
        r
    }

    fn at_end(&self) -> bool {
        self.i >= self.t.len()
    }

    fn peek(&self) -> Option<Sym> {
        self.t.get(self.i).copied()
    }

    fn peek_at(&self, k: usize) -> Option<Sym> {
        self.t.get(self.i + k).copied()
    }

    /// Note that `what` was expected at the cursor (kept only for the furthest position).
    fn fail(&mut self, what: &'static str) {
        if self.i > self.furthest {
            self.furthest = self.i;
            self.expected.clear();
        }
        if self.i == self.furthest && !self.expected.contains(&what) {
            self.expected.push(what);
        }
    }

    fn eat(&mut self, s: Sym) -> bool {
        if self.peek() == Some(s) {
            self.i += 1;
            true
        } else {
            self.fail(s.tag());
            false
        }
    }

    /// Consume the next symbol if `pred` accepts it; otherwise record `what` as expected.
    fn eat_if(&mut self, pred: fn(Sym) -> bool, what: &'static str) -> Option<Sym> {
        match self.peek() {
            Some(s) if pred(s) => {
                self.i += 1;
                Some(s)
            }
            _ => {
                self.fail(what);
                None
            }
        }
    }

    /// Consume the next symbol silently if `pred` accepts it (for optional trailing modifiers
    /// whose absence is not worth reporting).
    fn opt_if(&mut self, pred: fn(Sym) -> bool, what: &'static str) -> Option<Sym> {
        self.eat_if(pred, what)
    }

    // ---------------- signs ----------------

    fn sign(&mut self) -> Option<Sign> {
        // NONDOMINANT init1 act1*
        if let Some((nm_init, hand, location)) = attempt!(self, {
            if !self.eat(Sym::Nondominant) {
                return None;
            }
            self.init1()
        }) {
            let actions = self.acts(false);
            return Some(Sign {
                holdover: false,
                nondominant: true,
                symmetry: None,
                nm_init,
                config: Config::One { hand, location },
                actions,
            });
        }
        // symmetry init2 act2*
        if let Some(symmetry) = self.symmetry() {
            let (nm_init, config) = self.init2()?;
            let actions = self.acts(true);
            return Some(Sign {
                holdover: false,
                nondominant: false,
                symmetry: Some(symmetry),
                nm_init,
                config,
                actions,
            });
        }
        // init2 act1*
        if let Some((nm_init, config)) = attempt!(self, self.init2()) {
            let actions = self.acts(false);
            return Some(Sign {
                holdover: false,
                nondominant: false,
                symmetry: None,
                nm_init,
                config,
                actions,
            });
        }
        // NOMOTION NONDOMINANT? init1 act1*
        attempt!(self, {
            if !self.eat(Sym::Nomotion) {
                return None;
            }
            let nondominant = self.peek() == Some(Sym::Nondominant) && {
                let save = self.i;
                self.i += 1;
                let ok = attempt!(self, self.init1());
                self.i = save;
                ok.is_some()
            };
            if nondominant {
                self.i += 1;
            }
            let (nm_init, hand, location) = self.init1()?;
            let actions = self.acts(false);
            Some(Sign {
                holdover: true,
                nondominant,
                symmetry: None,
                nm_init,
                config: Config::One { hand, location },
                actions,
            })
        })
    }

    fn acts(&mut self, two: bool) -> Vec<Action> {
        let mut out = Vec::new();
        loop {
            let a = if two {
                attempt!(self, self.act2())
            } else {
                attempt!(self, self.act1())
            };
            match a {
                Some(a) => out.push(a),
                None => return out,
            }
        }
    }

    fn symmetry(&mut self) -> Option<Symmetry> {
        let lr = match self.peek() {
            Some(Sym::Symmlr) => true,
            Some(Sym::Symmpar) => false,
            _ => {
                self.fail("a symmetry operator");
                return None;
            }
        };
        self.i += 1;
        let mut s = Symmetry {
            lr,
            ..Symmetry::default()
        };
        if self.peek() == Some(Sym::Fingerstraightmod) {
            self.i += 1;
            s.oi = true;
            if self.peek() == Some(Sym::Largemod) {
                self.i += 1;
                s.ud = true;
            }
        } else if self.peek() == Some(Sym::Largemod) {
            self.i += 1;
            s.ud = true;
            if self.peek() == Some(Sym::Fingerstraightmod) {
                self.i += 1;
                s.oi = true;
            }
        }
        if self.peek() == Some(Sym::Alternatingmotion) {
            self.i += 1;
            s.outofphase = true;
        }
        if self.peek() == Some(Sym::Nonipsi) {
            self.i += 1;
            s.nonipsi = true;
        }
        Some(s)
    }

    fn nminit(&mut self) -> Vec<NonManual> {
        let mut out = Vec::new();
        while let Some(nm) = attempt!(self, {
            if !self.eat(Sym::Seqbegin) {
                return None;
            }
            let site = self.level_body_or_arm()?;
            let action = self.action1()?;
            if !self.eat(Sym::Seqend) {
                return None;
            }
            Some(NonManual { site, action })
        }) {
            out.push(nm);
        }
        out
    }

    fn init1(&mut self) -> Option<(Vec<NonManual>, HandCfg1, Option<Location1>)> {
        let nm = self.nminit();
        let hand = self.handcfg1()?;
        let loc = attempt!(self, self.location1());
        Some((nm, hand, loc))
    }

    fn init2(&mut self) -> Option<(Vec<NonManual>, Config)> {
        let nm = self.nminit();
        let config = self.minit2()?;
        Some((nm, config))
    }

    fn minit2(&mut self) -> Option<Config> {
        if let Some(hand) = attempt!(self, self.handcfg2()) {
            let location = attempt!(self, self.location2());
            return Some(Config::Two { hand, location });
        }
        if let Some(c) = attempt!(self, {
            if !self.eat(Sym::Parbegin) {
                return None;
            }
            let hand = self.handcfg1()?;
            if !self.eat(Sym::Plus) {
                return None;
            }
            let location = self.location1()?;
            if !self.eat(Sym::Parend) {
                return None;
            }
            Some(Config::NondomLocation { hand, location })
        }) {
            return Some(c);
        }
        attempt!(self, {
            if !self.eat(Sym::Parbegin) {
                return None;
            }
            let hand = self.handcfg1()?;
            let dom = self.location1()?;
            if !self.eat(Sym::Plus) {
                return None;
            }
            let nondom = attempt!(self, self.location1());
            if !self.eat(Sym::Parend) {
                return None;
            }
            Some(Config::SplitLocation { hand, dom, nondom })
        })
    }

    // ---------------- hand configuration ----------------

    fn handcfg2(&mut self) -> Option<HandCfg2> {
        if let Some(shape) = attempt!(self, self.handshape2()) {
            let orient = attempt!(self, self.orient2());
            return Some(HandCfg2::Shared { shape, orient });
        }
        attempt!(self, {
            if !self.eat(Sym::Parbegin) {
                return None;
            }
            let a = self.handcfg1()?;
            if !self.eat(Sym::Plus) {
                return None;
            }
            let b = self.handcfg1()?;
            if !self.eat(Sym::Parend) {
                return None;
            }
            Some(HandCfg2::Split(a, b))
        })
    }

    fn handcfg1(&mut self) -> Option<HandCfg1> {
        let shape = self.handshape1()?;
        let orient = attempt!(self, {
            let e = self.extfidir1()?;
            let p = self.palmor1()?;
            Some((e, p))
        });
        Some(HandCfg1 { shape, orient })
    }

    fn orient2(&mut self) -> Option<Orient2> {
        if let Some(o) = attempt!(self, {
            let e = self.extfidir2()?;
            let p = self.palmor2()?;
            Some(Orient2::Shared(e, p))
        }) {
            return Some(o);
        }
        self.split(|p| Some((p.extfidir1()?, p.palmor1()?)))
            .map(|(a, b)| Orient2::Split(a, b))
    }

    /// `( a + b )`: an item for each hand. On failure the cursor is where it was.
    fn split<T>(&mut self, mut item: impl FnMut(&mut Self) -> Option<T>) -> Option<(T, T)> {
        attempt!(self, {
            if !self.eat(Sym::Parbegin) {
                return None;
            }
            let a = item(self)?;
            if !self.eat(Sym::Plus) {
                return None;
            }
            let b = item(self)?;
            if !self.eat(Sym::Parend) {
                return None;
            }
            Some((a, b))
        })
    }

    fn handshape2(&mut self) -> Option<Handshape2> {
        if self.peek() == Some(Sym::Parbegin) {
            return self
                .split(Self::handshape1)
                .map(|(a, b)| Handshape2::Split(a, b));
        }
        self.handshape1().map(Handshape2::One)
    }

    fn handshape1(&mut self) -> Option<Handshape1> {
        let base = self.basic()?;
        let between = attempt!(self, {
            if !self.eat(Sym::Between) {
                return None;
            }
            self.basic()
        });
        let mut fingers = Vec::new();
        // A finger belongs to the finger list unless it starts a per-digit bending, a crossing
        // or a thumb-between (§6.4.6 rule 1).
        while let Some(f) = self.peek().filter(|&s| is_finger(s)) {
            let next = self.peek_at(1);
            let starts_other = next.is_some_and(is_bending)
                || (next.is_some_and(is_fingerpart) && self.peek_at(2).is_some_and(is_digit))
                || (next == Some(Sym::Between) && self.peek_at(2).is_some_and(is_finger));
            if starts_other {
                break;
            }
            self.i += 1;
            let opposed = self.peek() == Some(Sym::Largemod);
            if opposed {
                self.i += 1;
            }
            fingers.push((f, opposed));
        }
        let mut digit_bends = Vec::new();
        while let (Some(d), Some(b)) = (self.peek(), self.peek_at(1)) {
            if is_digit(d) && is_bending(b) {
                self.i += 2;
                digit_bends.push((d, b));
            } else {
                break;
            }
        }
        let mut crossings = Vec::new();
        while let (Some(a), Some(part), Some(b)) = (self.peek(), self.peek_at(1), self.peek_at(2)) {
            if is_digit(a) && is_fingerpart(part) && is_digit(b) {
                self.i += 3;
                crossings.push((a, part, b));
            } else {
                break;
            }
        }
        let thumb = match (self.peek(), self.peek_at(1), self.peek_at(2)) {
            (Some(a), Some(Sym::Between), Some(b)) if is_finger(a) && is_finger(b) => {
                self.i += 3;
                Some(ThumbSpecial::Between(a, b))
            }
            (Some(Sym::Between), _, _) => {
                self.i += 1;
                Some(ThumbSpecial::Enclosed)
            }
            (Some(Sym::Thumb), _, _) => {
                self.i += 1;
                Some(ThumbSpecial::Thumb)
            }
            (Some(p), _, _) if is_fingerpart(p) => {
                self.i += 1;
                Some(ThumbSpecial::Contact(p))
            }
            _ => None,
        };
        Some(Handshape1 {
            base,
            between,
            fingers,
            digit_bends,
            crossings,
            thumb,
        })
    }

    fn basic(&mut self) -> Option<Basic> {
        let class = self.eat_if(|s| is_shapeclass(s) || s == Sym::Nondominant, "a handshape")?;
        let etc = self.peek() == Some(Sym::Etc);
        if etc {
            self.i += 1;
        }
        let mut thumbpos = None;
        let mut bending = None;
        if let Some(t) = self.opt_if(is_thumbpos, "a thumb position") {
            thumbpos = Some(t);
            bending = self.opt_if(is_bending, "a finger bending");
        } else if let Some(b) = self.opt_if(is_bending, "a finger bending") {
            bending = Some(b);
            thumbpos = self.opt_if(is_thumbpos, "a thumb position");
        }
        Some(Basic {
            class,
            etc,
            thumbpos,
            bending,
        })
    }

    fn extfidir2(&mut self) -> Option<ExtFiDir2> {
        if self.peek() == Some(Sym::Parbegin) {
            return self
                .split(Self::extfidir1)
                .map(|(a, b)| ExtFiDir2::Split(a, b));
        }
        self.extfidir1().map(ExtFiDir2::One)
    }

    fn extfidir1(&mut self) -> Option<ExtFiDir1> {
        let dir = self.efd()?;
        let between = attempt!(self, {
            if !self.eat(Sym::Between) {
                return None;
            }
            self.efd()
        });
        let relative = self.peek() == Some(Sym::Orirelative);
        if relative {
            self.i += 1;
        }
        Some(ExtFiDir1 {
            dir,
            between,
            relative,
        })
    }

    fn efd(&mut self) -> Option<Efd> {
        use Sym::*;
        let first = self.eat_if(is_efd, "an extended finger direction")?;
        let second_ok: fn(Sym) -> bool = match first {
            Extfingerol | Extfingeror => |s| matches!(s, Extfingeruo | Extfingerdo),
            Extfingeril | Extfingerir => |s| matches!(s, Extfingerui | Extfingerdi),
            Extfingerui | Extfingerdi => |s| matches!(s, Extfingeril | Extfingerir),
            Extfingerdo | Extfingeruo => |s| matches!(s, Extfingerol | Extfingeror),
            _ => |_| false,
        };
        let second = self.opt_if(second_ok, "a second extended finger direction");
        Some(Efd(first, second))
    }

    fn palmor2(&mut self) -> Option<PalmOr2> {
        if self.peek() == Some(Sym::Parbegin) {
            return self.split(Self::palmor1).map(|(a, b)| PalmOr2::Split(a, b));
        }
        self.palmor1().map(PalmOr2::One)
    }

    fn palmor1(&mut self) -> Option<PalmOr1> {
        let dir = self.eat_if(is_palm, "a palm orientation")?;
        let mut between = None;
        let mut approx = false;
        if let Some(b) = attempt!(self, {
            if !self.eat(Sym::Between) {
                return None;
            }
            self.eat_if(is_palm, "a palm orientation")
        }) {
            between = Some(b);
        } else if self.peek() == Some(Sym::Etc) {
            self.i += 1;
            approx = true;
        }
        let relative = self.peek() == Some(Sym::Orirelative);
        if relative {
            self.i += 1;
        }
        Some(PalmOr1 {
            dir,
            between,
            approx,
            relative,
        })
    }

    // ---------------- locations ----------------

    fn location2(&mut self) -> Option<Location2> {
        if let Some(l) = attempt!(self, self.location1()) {
            return Some(Location2::One(l));
        }
        self.location2notone()
    }

    fn location2notone(&mut self) -> Option<Location2> {
        if let Some(hc) = attempt!(self, self.handconstellation()) {
            let body = attempt!(self, self.constellation_site());
            return Some(Location2::Constellation(hc, body));
        }
        attempt!(self, {
            if !self.eat(Sym::Parbegin) {
                return None;
            }
            let a = self.location1()?;
            if !self.eat(Sym::Plus) {
                return None;
            }
            let b = self.location1()?;
            if !self.eat(Sym::Parend) {
                return None;
            }
            Some(Location2::Split(a, b))
        })
    }

    /// `NEUTRALSPACE [ARMEXTENDED] | locationbody` after a hand constellation.
    fn constellation_site(&mut self) -> Option<LocationBodyArm> {
        if self.peek() == Some(Sym::Neutralspace) {
            self.i += 1;
            let armextended = self.peek() == Some(Sym::Armextended);
            if armextended {
                self.i += 1;
            }
            return Some(LocationBodyArm::Neutral { armextended });
        }
        self.location_site(Self::levelbody)
    }

    fn location1(&mut self) -> Option<Location1> {
        if let (Some(d), Some(Sym::Corefref)) = (self.peek(), self.peek_at(1))
            && is_digit(d)
        {
            self.i += 2;
            return Some(Location1::CorefRef(d));
        }
        if let Some(h) = attempt!(self, self.locationhand()) {
            return Some(Location1::Hand(h));
        }
        self.locationbodyarm().map(Location1::BodyArm)
    }

    fn locationbodyarm(&mut self) -> Option<LocationBodyArm> {
        if self.peek() == Some(Sym::Neutralspace) {
            self.i += 1;
            let armextended = self.peek() == Some(Sym::Armextended);
            if armextended {
                self.i += 1;
            }
            return Some(LocationBodyArm::Neutral { armextended });
        }
        if let Some(l) = attempt!(self, self.location_site(Self::levelbody)) {
            return Some(l);
        }
        self.location_site(Self::levelarm)
    }

    /// `level [BETWEEN level] [BEHIND] [contactbody]` for body or arm levels.
    fn location_site(&mut self, level: fn(&mut Self) -> Option<Level>) -> Option<LocationBodyArm> {
        let first = level(self)?;
        let second = attempt!(self, {
            if !self.eat(Sym::Between) {
                return None;
            }
            level(self)
        });
        let behind = self.peek() == Some(Sym::Behind);
        if behind {
            self.i += 1;
        }
        let contact = attempt!(self, self.contactbody());
        Some(LocationBodyArm::Site {
            first,
            second,
            behind,
            contact,
        })
    }

    fn side(&mut self) -> Option<Sym> {
        self.opt_if(|s| matches!(s, Sym::Lrat | Sym::Lrbeside), "a side")
    }

    fn levelbody(&mut self) -> Option<Level> {
        let side_before = self.side();
        let site = self.eat_if(|s| is_locbody(s) || is_locsided(s), "a location")?;
        let upper_lower = if matches!(site, Sym::Eyes | Sym::Lips | Sym::Teeth) {
            self.opt_if(
                |s| matches!(s, Sym::Doublebent | Sym::Doublehooked),
                "hamdoublebent or hamdoublehooked",
            )
        } else {
            None
        };
        let etc = self.peek() == Some(Sym::Etc);
        if etc {
            self.i += 1;
        }
        let side_after = if side_before.is_none() {
            self.side()
        } else {
            None
        };
        Some(Level {
            side_before,
            site,
            upper_lower,
            etc,
            dorsal_palmar: None,
            side_after,
        })
    }

    fn levelarm(&mut self) -> Option<Level> {
        let side_before = self.side();
        let site = self.eat_if(is_locarm, "an arm location")?;
        let etc = self.peek() == Some(Sym::Etc);
        if etc {
            self.i += 1;
        }
        let dorsal_palmar = self.opt_if(|s| matches!(s, Sym::Handback | Sym::Palm), "a side");
        let side_after = if side_before.is_none() {
            self.side()
        } else {
            None
        };
        Some(Level {
            side_before,
            site,
            upper_lower: None,
            etc,
            dorsal_palmar,
            side_after,
        })
    }

    fn level_body_or_arm(&mut self) -> Option<Level> {
        if let Some(l) = attempt!(self, self.levelbody()) {
            return Some(l);
        }
        self.levelarm()
    }

    fn levelhand(&mut self) -> Option<HandLevel> {
        let side_before = self.side();
        let site = match self.peek() {
            Some(s) if is_handpart(s) => {
                self.i += 1;
                HandSite::Part(s)
            }
            Some(s) if is_fingerpart(s) => {
                self.i += 1;
                let mut digits = Vec::new();
                while let Some(d) = self.peek().filter(|&d| is_digit(d)) {
                    self.i += 1;
                    digits.push(d);
                }
                HandSite::FingerPart(s, digits)
            }
            Some(s) if is_digit(s) => {
                let mut digits = Vec::new();
                while let Some(d) = self.peek().filter(|&d| is_digit(d)) {
                    self.i += 1;
                    digits.push(d);
                }
                let part = self.opt_if(is_fingerpart, "a finger part");
                HandSite::Digits(digits, part)
            }
            _ => {
                self.fail("a location");
                return None;
            }
        };
        let dorsal_palmar = self.opt_if(|s| matches!(s, Sym::Handback | Sym::Palm), "a side");
        let side_after = if side_before.is_none() {
            self.side()
        } else {
            None
        };
        Some(HandLevel {
            side_before,
            site,
            dorsal_palmar,
            side_after,
        })
    }

    fn locationhand(&mut self) -> Option<LocationHand> {
        let first = self.levelhand()?;
        let second = attempt!(self, {
            if !self.eat(Sym::Between) {
                return None;
            }
            self.levelhand()
        });
        let contact = attempt!(self, self.contacthand());
        Some(LocationHand {
            first,
            second,
            contact,
        })
    }

    fn contactbody(&mut self) -> Option<Contact> {
        if let Some(c) = self.opt_if(
            |s| matches!(s, Sym::Touch | Sym::Close | Sym::Armextended),
            "a contact",
        ) {
            return Some(Contact::Plain(c));
        }
        self.contactofhand()
    }

    fn contacthand(&mut self) -> Option<Contact> {
        if let Some(c) = self.eat_if(is_contact, "a contact") {
            return Some(Contact::Plain(c));
        }
        self.contactofhand()
    }

    fn contactofhand(&mut self) -> Option<Contact> {
        attempt!(self, {
            if !self.eat(Sym::Seqbegin) {
                return None;
            }
            let contact = self.eat_if(is_contact, "a contact")?;
            let (first, second) = if let Some(h) = attempt!(self, self.levelhand()) {
                let second = attempt!(self, {
                    if !self.eat(Sym::Between) {
                        return None;
                    }
                    self.levelhand()
                });
                (ContactSite::Hand(h), second.map(ContactSite::Hand))
            } else {
                let a = self.levelarm()?;
                let second = attempt!(self, {
                    if !self.eat(Sym::Between) {
                        return None;
                    }
                    self.levelarm()
                });
                (ContactSite::Arm(a), second.map(ContactSite::Arm))
            };
            if !self.eat(Sym::Seqend) {
                return None;
            }
            Some(Contact::OfHand {
                contact,
                first,
                second,
            })
        })
    }

    fn handconstellation(&mut self) -> Option<HandConstellation> {
        let pair = attempt!(self, {
            if !self.eat(Sym::Parbegin) {
                return None;
            }
            let a = self.locationhand()?;
            if !self.eat(Sym::Plus) {
                return None;
            }
            let b = self.locationhand()?;
            if !self.eat(Sym::Parend) {
                return None;
            }
            Some((a, b))
        });
        let contact = self.contacthand()?;
        Some(HandConstellation { pair, contact })
    }

    // ---------------- actions ----------------

    fn act1(&mut self) -> Option<Action> {
        self.nested(Self::act1_inner)
    }

    fn act1_inner(&mut self) -> Option<Action> {
        let kind = self.act1_kind()?;
        let rep = attempt!(self, self.repetitions());
        Some(Action { kind, rep })
    }

    fn act1_kind(&mut self) -> Option<ActionKind> {
        if let Some(motion) = attempt!(self, self.action1()) {
            let target = if let Some(hc) = attempt!(self, self.handconstellation()) {
                Some(Target::Constellation(hc))
            } else {
                attempt!(self, self.location1()).map(|l| {
                    let bounce = self.peek() == Some(Sym::Largemod);
                    if bounce {
                        self.i += 1;
                    }
                    Target::Location(l, bounce)
                })
            };
            return Some(ActionKind::Move { motion, target });
        }
        self.bracketed_acts(Self::act1)
    }

    /// `( act+ )`, `[ site act ]`, `[ act+ ]`, `{ act+ }`.
    fn bracketed_acts(&mut self, act: fn(&mut Self) -> Option<Action>) -> Option<ActionKind> {
        match self.peek() {
            Some(Sym::Parbegin) => attempt!(self, {
                self.i += 1;
                let v = self.list_until(act, Sym::Parend)?;
                Some(ActionKind::Par(v))
            }),
            Some(Sym::Seqbegin) => {
                if let Some(k) = attempt!(self, {
                    self.i += 1;
                    let site = self.level_body_or_arm()?;
                    let a = act(self)?;
                    if !self.eat(Sym::Seqend) {
                        return None;
                    }
                    Some(ActionKind::NonManual {
                        site,
                        action: Box::new(a),
                    })
                }) {
                    return Some(k);
                }
                attempt!(self, {
                    self.i += 1;
                    let v = self.list_until(act, Sym::Seqend)?;
                    Some(ActionKind::Seq(v))
                })
            }
            Some(Sym::Fusionbegin) => attempt!(self, {
                self.i += 1;
                let v = self.list_until(act, Sym::Fusionend)?;
                Some(ActionKind::Fused(v))
            }),
            _ => {
                self.fail("a motion");
                None
            }
        }
    }

    /// One or more items, then `end`.
    fn list_until<T>(&mut self, item: fn(&mut Self) -> Option<T>, end: Sym) -> Option<Vec<T>> {
        let mut v = Vec::new();
        while let Some(x) = attempt!(self, item(self)) {
            v.push(x);
        }
        if v.is_empty() || !self.eat(end) {
            return None;
        }
        Some(v)
    }

    fn act2(&mut self) -> Option<Action> {
        self.nested(Self::act2_inner)
    }

    fn act2_inner(&mut self) -> Option<Action> {
        // action1 location2notone repetitions?
        if let Some(a) = attempt!(self, {
            let motion = self.action1()?;
            let target = self.location2notone()?;
            Some(ActionKind::Move {
                motion,
                target: Some(Target::Two(target)),
            })
        }) {
            let rep = attempt!(self, self.repetitions());
            return Some(Action { kind: a, rep });
        }
        if let Some(a) = attempt!(self, self.act1()) {
            return Some(a);
        }
        let kind = attempt!(self, {
            // ( action1+ + action1+ ) location2
            if !self.eat(Sym::Parbegin) {
                return None;
            }
            let mut dom = Vec::new();
            while let Some(a) = attempt!(self, self.action1()) {
                dom.push(a);
            }
            if dom.is_empty() || !self.eat(Sym::Plus) {
                return None;
            }
            let mut nondom = Vec::new();
            while let Some(a) = attempt!(self, self.action1()) {
                nondom.push(a);
            }
            if nondom.is_empty() || !self.eat(Sym::Parend) {
                return None;
            }
            let target = self.location2()?;
            Some(ActionKind::SplitTarget {
                dom,
                nondom,
                target,
            })
        })
        .or_else(|| {
            attempt!(self, {
                // ( act1+ + act1+ )
                if !self.eat(Sym::Parbegin) {
                    return None;
                }
                let mut dom = Vec::new();
                while let Some(a) = attempt!(self, self.act1()) {
                    dom.push(a);
                }
                if dom.is_empty() || !self.eat(Sym::Plus) {
                    return None;
                }
                let mut nondom = Vec::new();
                while let Some(a) = attempt!(self, self.act1()) {
                    nondom.push(a);
                }
                if nondom.is_empty() || !self.eat(Sym::Parend) {
                    return None;
                }
                Some(ActionKind::Split { dom, nondom })
            })
        })
        .or_else(|| {
            // ( act2+ ) [ act2+ ] { act2+ }
            let end = match self.peek() {
                Some(Sym::Parbegin) => Sym::Parend,
                Some(Sym::Seqbegin) => Sym::Seqend,
                Some(Sym::Fusionbegin) => Sym::Fusionend,
                _ => {
                    self.fail("a motion");
                    return None;
                }
            };
            attempt!(self, {
                self.i += 1;
                let v = self.list_until(Self::act2, end)?;
                Some(match end {
                    Sym::Parend => ActionKind::Par(v),
                    Sym::Seqend => ActionKind::Seq(v),
                    _ => ActionKind::Fused(v),
                })
            })
        })?;
        let rep = attempt!(self, self.repetitions());
        Some(Action { kind, rep })
    }

    fn action1(&mut self) -> Option<Action1> {
        self.nested(Self::action1_inner)
    }

    fn action1_inner(&mut self) -> Option<Action1> {
        if self.peek() == Some(Sym::Nomotion) {
            self.i += 1;
            return Some(Action1::NoMotion);
        }
        if let Some(mv) = attempt!(self, self.simplemove()) {
            let mut manner = Vec::new();
            while let Some(m) = self.opt_if(is_manner, "a manner") {
                manner.push(m);
            }
            let bouncing = !manner.is_empty() && self.peek() == Some(Sym::Largemod);
            if bouncing {
                self.i += 1;
            }
            return Some(Action1::Move {
                mv,
                manner,
                bouncing,
            });
        }
        if let Some(d) = attempt!(self, {
            if !self.eat(Sym::Seqbegin) {
                return None;
            }
            let mut digits = Vec::new();
            while let Some(d) = self.opt_if(is_digit, "a digit") {
                digits.push(d);
            }
            if digits.is_empty() || !self.eat(Sym::Fingerplay) || !self.eat(Sym::Seqend) {
                return None;
            }
            Some(Action1::FingerplayDigits(digits))
        }) {
            return Some(d);
        }
        let end = match self.peek() {
            Some(Sym::Parbegin) => Sym::Parend,
            Some(Sym::Seqbegin) => Sym::Seqend,
            Some(Sym::Fusionbegin) => Sym::Fusionend,
            _ => {
                self.fail("a motion");
                return None;
            }
        };
        attempt!(self, {
            self.i += 1;
            let v = self.list_until(Self::action1, end)?;
            Some(match end {
                Sym::Parend => Action1::Par(v),
                Sym::Seqend => Action1::Seq(v),
                _ => Action1::Fused(v),
            })
        })
    }

    fn size(&mut self) -> Option<Sym> {
        self.opt_if(|s| matches!(s, Sym::Smallmod | Sym::Largemod), "a size")
    }

    fn sizechange(&mut self) -> Option<SizeChange> {
        let dir = self.opt_if(
            |s| matches!(s, Sym::Increasing | Sym::Decreasing),
            "a size change",
        )?;
        let size = self.size();
        Some(SizeChange { dir, size })
    }

    fn simplemove(&mut self) -> Option<SimpleMove> {
        let kind = match self.peek() {
            Some(s) if is_arrow(s) => {
                self.i += 1;
                let between = attempt!(self, {
                    if !self.eat(Sym::Between) {
                        return None;
                    }
                    self.eat_if(is_arrow, "a straight movement")
                });
                let size = self.size();
                let mut arcs = None;
                let mut zigzag = None;
                if let Some(first) = self.opt_if(is_arc, "an arc") {
                    let second = self.opt_if(is_arc, "an arc");
                    let size = self.size();
                    arcs = Some(Arcs {
                        first,
                        second,
                        size,
                    });
                } else if let Some(style) = self.opt_if(
                    |s| matches!(s, Sym::Zigzag | Sym::Wavy),
                    "hamzigzag or hamwavy",
                ) {
                    let size = self.size();
                    let ellipse = self.opt_if(is_ellipse, "an ellipse direction");
                    let sizechange = self.sizechange();
                    zigzag = Some(Zigzag {
                        style,
                        size,
                        ellipse,
                        sizechange,
                    });
                }
                MoveKind::Straight {
                    dir: s,
                    between,
                    size,
                    arcs,
                    zigzag,
                }
            }
            Some(s) if is_circle(s) => {
                self.i += 1;
                let between = attempt!(self, {
                    if !self.eat(Sym::Between) {
                        return None;
                    }
                    self.eat_if(is_circle, "a circular movement")
                });
                let size = self.size();
                let revolutions = self.revolutions();
                let ellipse = self
                    .opt_if(is_ellipse, "an ellipse direction")
                    .map(|e| (e, self.size()));
                let sizechange = self.sizechange();
                MoveKind::Circle {
                    axis: s,
                    between,
                    size,
                    revolutions,
                    ellipse,
                    sizechange,
                }
            }
            Some(s @ (Sym::Movecross | Sym::Movex)) => {
                self.i += 1;
                MoveKind::Cross(s, self.size())
            }
            Some(s) if is_wrist(s) => {
                self.i += 1;
                MoveKind::Wrist(s, self.size())
            }
            Some(Sym::Replace) => MoveKind::Replace(self.replacement()?),
            Some(Sym::Fingerplay) => {
                self.i += 1;
                MoveKind::Fingerplay
            }
            _ => {
                self.fail("a motion");
                return None;
            }
        };
        let brushing = attempt!(self, {
            if !self.eat(Sym::Seqbegin) || !self.eat(Sym::Brushing) {
                return None;
            }
            let l = self.location1()?;
            if !self.eat(Sym::Seqend) {
                return None;
            }
            Some(l)
        });
        let coref_tag = match (self.peek(), self.peek_at(1)) {
            (Some(d), Some(Sym::Coreftag)) if is_digit(d) => {
                self.i += 2;
                Some(d)
            }
            _ => None,
        };
        Some(SimpleMove {
            kind,
            brushing,
            coref_tag,
        })
    }

    fn revolutions(&mut self) -> Revolutions {
        let mut r = Revolutions {
            start: self.opt_if(is_clock, "a clock position"),
            ..Revolutions::default()
        };
        while r.full < 2 && self.peek() == Some(Sym::Clockfull) {
            self.i += 1;
            r.full += 1;
        }
        if r.start.is_some() || r.full > 0 {
            r.end = self.opt_if(is_clock, "a clock position");
        }
        r
    }

    fn replacement(&mut self) -> Option<Replacement> {
        if !self.eat(Sym::Replace) {
            return None;
        }
        let sizechange = self.sizechange();
        if let Some(shape) = attempt!(self, self.handshape1()) {
            let tail = if let Some(t) = attempt!(self, self.splittail()) {
                t
            } else {
                let extfidir = attempt!(self, self.extfidir1());
                let palmor = attempt!(self, self.palmor1());
                if extfidir.is_none() && palmor.is_none() {
                    ReplaceTail::None
                } else {
                    ReplaceTail::Plain(Tail { extfidir, palmor })
                }
            };
            return Some(Replacement {
                sizechange,
                shape: Some(shape),
                tail,
            });
        }
        if let Some(t) = attempt!(self, self.splittail()) {
            return Some(Replacement {
                sizechange,
                shape: None,
                tail: t,
            });
        }
        let tail = self.tail()?;
        Some(Replacement {
            sizechange,
            shape: None,
            tail: ReplaceTail::Plain(tail),
        })
    }

    fn splittail(&mut self) -> Option<ReplaceTail> {
        if !self.eat(Sym::Parbegin) {
            return None;
        }
        let a = self.tail()?;
        if !self.eat(Sym::Plus) {
            return None;
        }
        let b = if self.peek() == Some(Sym::Nomotion) {
            self.i += 1;
            None
        } else {
            Some(self.tail()?)
        };
        if !self.eat(Sym::Parend) {
            return None;
        }
        Some(ReplaceTail::Split(a, b))
    }

    /// `extfidir1 palmor1? | palmor1`
    fn tail(&mut self) -> Option<Tail> {
        if let Some(e) = attempt!(self, self.extfidir1()) {
            let p = attempt!(self, self.palmor1());
            return Some(Tail {
                extfidir: Some(e),
                palmor: p,
            });
        }
        let p = self.palmor1()?;
        Some(Tail {
            extfidir: None,
            palmor: Some(p),
        })
    }

    fn repetitions(&mut self) -> Option<Repetitions> {
        // [ REPEATFROMSTARTSEVERAL ETC ellipsedir ]
        if let Some(e) = attempt!(self, {
            if !self.eat(Sym::Seqbegin)
                || !self.eat(Sym::Repeatfromstartseveral)
                || !self.eat(Sym::Etc)
            {
                return None;
            }
            let e = self.eat_if(is_ellipse, "an ellipse direction")?;
            if !self.eat(Sym::Seqend) {
                return None;
            }
            Some(e)
        }) {
            return Some(Repetitions {
                kind: RepKind::ApproxEllipse(e),
                sizechange: None,
                alternating: 0,
            });
        }
        let kind = if let Some(first) = self.opt_if(is_repetition, "a repetition") {
            let mut second = None;
            let mut etc = false;
            if self.peek() == Some(Sym::Etc) {
                self.i += 1;
                etc = true;
            } else {
                second = self.opt_if(is_repetition, "a repetition");
            }
            RepKind::Plain { first, second, etc }
        } else if let Some(k) = attempt!(self, {
            if !self.eat(Sym::Seqbegin) {
                return None;
            }
            let rep = self.eat_if(is_repetition, "a repetition")?;
            let arrow = self.eat_if(is_arrow, "a straight movement")?;
            let size = self.size();
            let sizechange = self.sizechange();
            if !self.eat(Sym::Seqend) {
                return None;
            }
            Some(RepKind::Moving {
                rep,
                arrow,
                size,
                sizechange,
            })
        }) {
            k
        } else {
            RepKind::None
        };
        let sizechange = if matches!(kind, RepKind::None) {
            None
        } else {
            self.sizechange()
        };
        let mut alternating = 0;
        while alternating < 2 && self.peek() == Some(Sym::Alternatingmotion) {
            self.i += 1;
            alternating += 1;
        }
        if matches!(kind, RepKind::None) && alternating == 0 {
            self.fail("a repetition");
            return None;
        }
        Some(Repetitions {
            kind,
            sizechange,
            alternating,
        })
    }
}

// ---------------- symbol classes ----------------

pub(crate) fn is_shapeclass(s: Sym) -> bool {
    use Sym::*;
    matches!(
        s,
        Fist | Flathand
            | Finger2
            | Finger23
            | Finger23spread
            | Finger2345
            | Pinch12
            | Pinchall
            | Pinch12open
            | Cee12
            | Ceeall
            | Cee12open
    )
}

pub(crate) fn is_thumbpos(s: Sym) -> bool {
    matches!(
        s,
        Sym::Thumboutmod | Sym::Thumbacrossmod | Sym::Thumbopenmod
    )
}

pub(crate) fn is_bending(s: Sym) -> bool {
    use Sym::*;
    matches!(
        s,
        Fingerstraightmod | Fingerbendmod | Fingerhookedmod | Doublebent | Doublehooked
    )
}

pub(crate) fn is_finger(s: Sym) -> bool {
    use Sym::*;
    matches!(s, Indexfinger | Middlefinger | Ringfinger | Pinky)
}

pub(crate) fn is_digit(s: Sym) -> bool {
    s == Sym::Thumb || is_finger(s)
}

pub(crate) fn is_fingerpart(s: Sym) -> bool {
    use Sym::*;
    matches!(
        s,
        Fingertip | Fingernail | Fingerpad | Fingermidjoint | Fingerbase | Fingerside
    )
}

pub(crate) fn is_efd(s: Sym) -> bool {
    (Sym::Extfingeru as usize..=Sym::Extfingeruo as usize).contains(&(s as usize))
}

pub(crate) fn is_palm(s: Sym) -> bool {
    (Sym::Palmu as usize..=Sym::Palmul as usize).contains(&(s as usize))
}

pub(crate) fn is_locbody(s: Sym) -> bool {
    use Sym::*;
    matches!(
        s,
        Head | Headtop
            | Forehead
            | Eyebrows
            | Nose
            | Nostrils
            | Tongue
            | Chin
            | Underchin
            | Neck
            | Shouldertop
            | Shoulders
            | Chest
            | Stomach
            | Belowstomach
            | Eyes
            | Lips
            | Teeth
    )
}

pub(crate) fn is_locsided(s: Sym) -> bool {
    matches!(s, Sym::Ear | Sym::Earlobe | Sym::Cheek)
}

pub(crate) fn is_locarm(s: Sym) -> bool {
    matches!(
        s,
        Sym::Upperarm | Sym::Elbow | Sym::Elbowinside | Sym::Lowerarm
    )
}

pub(crate) fn is_handpart(s: Sym) -> bool {
    use Sym::*;
    matches!(
        s,
        Wristback | Wristpulse | Thumbball | Palm | Handback | Thumbside | Pinkyside
    )
}

fn is_contact(s: Sym) -> bool {
    matches!(s, Sym::Touch | Sym::Close | Sym::Interlock | Sym::Cross)
}

pub(crate) fn is_arrow(s: Sym) -> bool {
    (Sym::Moveu as usize..=Sym::Moveuo as usize).contains(&(s as usize))
}

pub(crate) fn is_circle(s: Sym) -> bool {
    (Sym::Circleo as usize..=Sym::Circler as usize).contains(&(s as usize))
        || (Sym::Circleul as usize..=Sym::Circleuo as usize).contains(&(s as usize))
}

fn is_wrist(s: Sym) -> bool {
    use Sym::*;
    matches!(s, Nodding | Swinging | Twisting | Stircw | Stirccw)
}

fn is_arc(s: Sym) -> bool {
    matches!(s, Sym::Arcl | Sym::Arcu | Sym::Arcr | Sym::Arcd)
}

fn is_ellipse(s: Sym) -> bool {
    matches!(
        s,
        Sym::Ellipseh | Sym::Ellipseur | Sym::Ellipsev | Sym::Ellipseul
    )
}

fn is_clock(s: Sym) -> bool {
    (Sym::Clocku as usize..=Sym::Clockur as usize).contains(&(s as usize))
}

fn is_manner(s: Sym) -> bool {
    use Sym::*;
    matches!(s, Fast | Slow | Tense | Rest | Halt)
}

fn is_repetition(s: Sym) -> bool {
    use Sym::*;
    matches!(
        s,
        Repeatfromstart
            | Repeatfromstartseveral
            | Repeatcontinue
            | Repeatcontinueseveral
            | Repeatreverse
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn syms(tags: &str) -> Vec<Sym> {
        tags.split_whitespace()
            .map(|t| Sym::from_tag(&format!("ham{t}")).unwrap())
            .collect()
    }

    #[test]
    fn typed_tree_of_a_two_handed_sign() {
        let signs = parse(&syms(
            "symmlr flathand extfingeru palml chest moveo repeatfromstart",
        ))
        .unwrap();
        let [sign] = signs.0.as_slice() else {
            panic!("{signs:?}")
        };
        assert_eq!(
            sign.symmetry,
            Some(Symmetry {
                lr: true,
                ..Symmetry::default()
            })
        );
        let Config::Two {
            hand: HandCfg2::Shared { shape, orient },
            location: Some(Location2::One(Location1::BodyArm(LocationBodyArm::Site { first, .. }))),
        } = &sign.config
        else {
            panic!("{:?}", sign.config)
        };
        assert!(matches!(shape, Handshape2::One(h) if h.base.class == Sym::Flathand));
        assert!(
            matches!(orient, Some(Orient2::Shared(ExtFiDir2::One(_), PalmOr2::One(p))) if p.dir == Sym::Palml)
        );
        assert_eq!(first.site, Sym::Chest);
        let [action] = sign.actions.as_slice() else {
            panic!("{:?}", sign.actions)
        };
        assert!(matches!(
            &action.rep,
            Some(Repetitions {
                kind: RepKind::Plain {
                    first: Sym::Repeatfromstart,
                    second: None,
                    etc: false
                },
                ..
            })
        ));
    }

    #[test]
    fn furthest_failure_is_reported_with_expectations() {
        let e = parse(&syms(
            "flathand extfingeru palml chest moveo fingertip fist",
        ))
        .unwrap_err();
        assert_eq!(e.index, 6);
        assert!(!e.too_deep);
        assert!(
            e.expected.iter().any(|x| x == "the end of the sign"),
            "{e:?}"
        );
        let e = parse(&syms("extfingeru")).unwrap_err();
        assert_eq!(
            (e.index, e.expected.contains(&"a handshape".to_string())),
            (0, true),
            "{e:?}"
        );
    }
}
