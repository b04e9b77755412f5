//! Value sets shared across the manual part (sigml.md §1.1), and the machinery that makes
//! each closed value set an enum with its SiGML spelling.

use std::borrow::Cow;

/// A value that can be read from and written to a SiGML attribute.
pub trait AttrValue: Sized {
    /// Parse the attribute text; `None` if it is not a valid value.
    fn parse_value(text: &str) -> Option<Self>;
    /// The SiGML spelling.
    fn value(&self) -> Cow<'static, str>;
    /// What a valid value looks like, for error messages.
    fn expected() -> Cow<'static, str>;
}

/// Declare a closed SiGML value set as an enum. Each variant has its canonical code and
/// optional alternative spellings accepted when reading (e.g. the long forms of non-manual
/// codes).
macro_rules! vocabulary {
    ($(#[$meta:meta])* $name:ident {
        $($(#[$vmeta:meta])* $variant:ident = $code:literal $(| $alt:literal)*,)+
    }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum $name {
            $($(#[$vmeta])* $variant,)+
        }

        impl $name {
            /// Every value, in the DTD's order.
            pub const ALL: &'static [$name] = &[$($name::$variant,)+];

            /// The SiGML code.
            pub fn code(self) -> &'static str {
                match self {
                    $($name::$variant => $code,)+
                }
            }

            /// The value for a SiGML code (or an accepted alternative spelling).
            pub fn from_code(text: &str) -> Option<Self> {
                match text {
                    $($code $(| $alt)* => Some($name::$variant),)+
                    _ => None,
                }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.code())
            }
        }

        impl $crate::document::vocabulary::AttrValue for $name {
            fn parse_value(text: &str) -> Option<Self> {
                Self::from_code(text)
            }
            fn value(&self) -> std::borrow::Cow<'static, str> {
                std::borrow::Cow::Borrowed(self.code())
            }
            fn expected() -> std::borrow::Cow<'static, str> {
                let codes: Vec<&str> = Self::ALL.iter().map(|v| v.code()).collect();
                std::borrow::Cow::Owned(format!("one of {}", codes.join(" ")))
            }
        }
    };
}
pub(crate) use vocabulary;

impl AttrValue for f32 {
    fn parse_value(text: &str) -> Option<Self> {
        let v: f32 = text.trim().parse().ok()?;
        v.is_finite().then_some(v)
    }
    fn value(&self) -> Cow<'static, str> {
        Cow::Owned(self.to_string())
    }
    fn expected() -> Cow<'static, str> {
        Cow::Borrowed("a finite number")
    }
}

impl AttrValue for bool {
    fn parse_value(text: &str) -> Option<Self> {
        match text {
            "true" => Some(true),
            "false" => Some(false),
            _ => None,
        }
    }
    fn value(&self) -> Cow<'static, str> {
        Cow::Borrowed(if *self { "true" } else { "false" })
    }
    fn expected() -> Cow<'static, str> {
        Cow::Borrowed("true or false")
    }
}

/// A list of digits, 1 = thumb … 5 = little finger (e.g. `"23"` = index and middle), in
/// the order written. At most five, each at most once.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct Digits(Vec<u8>);

impl Digits {
    /// Digits from numbers 1..=5; `None` if one is out of range, repeated, or more than five.
    pub fn new(digits: &[u8]) -> Option<Self> {
        let ok = digits.len() <= 5
            && digits.iter().all(|d| (1..=5).contains(d))
            && digits
                .iter()
                .enumerate()
                .all(|(i, d)| !digits.iter().take(i).any(|e| e == d));
        ok.then(|| Self(digits.to_vec()))
    }

    /// The digits in written order.
    pub fn as_slice(&self) -> &[u8] {
        &self.0
    }

    /// Whether `digit` is in the list.
    pub fn contains(&self, digit: u8) -> bool {
        self.0.contains(&digit)
    }
}

impl AttrValue for Digits {
    fn parse_value(text: &str) -> Option<Self> {
        if text.is_empty() || text.len() > 5 {
            return None;
        }
        let digits: Option<Vec<u8>> = text
            .chars()
            .map(|c| c.to_digit(10).and_then(|d| u8::try_from(d).ok()))
            .collect();
        Self::new(&digits?)
    }
    fn value(&self) -> Cow<'static, str> {
        Cow::Owned(self.0.iter().map(|d| char::from(b'0' + d)).collect())
    }
    fn expected() -> Cow<'static, str> {
        Cow::Borrowed("a string of distinct digits 1-5")
    }
}

/// An ordered pair of digits (`contactpair`, `thumbbetween`): first, second.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct DigitPair(pub u8, pub u8);

impl AttrValue for DigitPair {
    fn parse_value(text: &str) -> Option<Self> {
        let mut chars = text.chars();
        let a = u8::try_from(chars.next()?.to_digit(10)?).ok()?;
        let b = u8::try_from(chars.next()?.to_digit(10)?).ok()?;
        let ok = chars.next().is_none() && (1..=5).contains(&a) && (1..=5).contains(&b);
        ok.then_some(Self(a, b))
    }
    fn value(&self) -> Cow<'static, str> {
        Cow::Owned(format!("{}{}", self.0, self.1))
    }
    fn expected() -> Cow<'static, str> {
        Cow::Borrowed("two digits 1-5")
    }
}

/// A single finger digit 2..=5 (`opposedfinger`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Finger(pub u8);

impl AttrValue for Finger {
    fn parse_value(text: &str) -> Option<Self> {
        let d: u8 = text.parse().ok()?;
        (2..=5).contains(&d).then_some(Self(d))
    }
    fn value(&self) -> Cow<'static, str> {
        Cow::Owned(self.0.to_string())
    }
    fn expected() -> Cow<'static, str> {
        Cow::Borrowed("a finger digit 2-5")
    }
}

vocabulary! {
    /// One of the 26 directions of the cube around the signer (sigml.md §1.1): `u`, `ol`, `uir`, …
    Direction {
        Up = "u",
        UpRight = "ur",
        Right = "r",
        DownRight = "dr",
        Down = "d",
        DownLeft = "dl",
        Left = "l",
        UpLeft = "ul",
        OutLeft = "ol",
        Out = "o",
        OutRight = "or",
        InLeft = "il",
        In = "i",
        InRight = "ir",
        UpOut = "uo",
        DownOut = "do",
        DownIn = "di",
        UpIn = "ui",
        UpOutLeft = "uol",
        DownOutLeft = "dol",
        DownInLeft = "dil",
        UpInLeft = "uil",
        UpOutRight = "uor",
        DownOutRight = "dor",
        DownInRight = "dir",
        UpInRight = "uir",
    }
}

vocabulary! {
    /// One of the 8 directions on a vertical circle facing the signer: palm orientation, curve, clock positions.
    Direction8 {
        Up = "u",
        UpRight = "ur",
        Right = "r",
        DownRight = "dr",
        Down = "d",
        DownLeft = "dl",
        Left = "l",
        UpLeft = "ul",
    }
}

vocabulary! {
    /// Long axis of an ellipse in the vertical plane.
    EllipseDirection {
        Horizontal = "h",
        RisingRight = "ur",
        Vertical = "v",
        RisingLeft = "ul",
    }
}

vocabulary! {
    /// Size modifier; absent = normal size.
    Size {
        Small = "small",
        Big = "big",
    }
}

vocabulary! {
    /// Growing or shrinking.
    IncrDecr {
        Increasing = "increasing",
        Decreasing = "decreasing",
    }
}

vocabulary! {
    /// Which side of a site.
    Side {
        LeftBeside = "left_beside",
        LeftAt = "left_at",
        RightAt = "right_at",
        RightBeside = "right_beside",
        Front = "front",
        Back = "back",
        Dorsal = "dorsal",
        Palmar = "palmar",
        Radial = "radial",
        Ulnar = "ulnar",
    }
}

vocabulary! {
    /// Label of a named location (`def_locname` / `use_locname`).
    LocName {
        L1 = "1",
        L2 = "2",
        L3 = "3",
        L4 = "4",
        L5 = "5",
    }
}
