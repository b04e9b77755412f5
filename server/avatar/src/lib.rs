//! Signing avatars: JASigning ARP files read, validated, written back and exported to glTF.
//!
//! An ARP avatar folder holds the avatardef binary ([`avatardef`]: mesh, skin, bind skeleton,
//! idle animation), `asd.xml` ([`asd`]: joints, reference pose, scale, feature sites),
//! `config.xml` merged over `COMMON/config.xml` ([`config`]), `nonmanuals.xml`
//! ([`nonmanuals`]) and a PNG texture ([`texture`]). [`Avatar::load`] reads them all, naming
//! the file (and line/column or byte offset) in every error; [`validate()`] checks the result
//! against the signing-avatar requirements. Loaded avatars are immutable and meant to be
//! shared as `Arc<Avatar>`.
//!
//! ```no_run
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! use signcast_avatar::{Avatar, validate};
//! // COMMON is found at DIR/../COMMON/config.xml unless given.
//! let anna = Avatar::load("avatars/anna".as_ref(), None)?;
//! let report = validate(&anna);
//! println!("{} sites, {} errors", anna.asd.sites.len(), report.errors);
//! # Ok(()) }
//! ```
//!
//! The config override rule on two small documents (the avatar wins attribute by attribute;
//! children are paired by tag name; what only COMMON has is added):
//!
//! ```
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! use signcast_avatar::{config, xml};
//! let avatar = xml::parse(r#"<config><gesturetiming CIRCLE="3.0"/></config>"#)?;
//! let common = xml::parse(
//!     r#"<config><gesturetiming STD_MOVE="0.27" CIRCLE="1.5"/><morphtimes fast="0.39"/></config>"#,
//! )?;
//! let merged = config::merge(avatar, common);
//! let timing = merged.child("gesturetiming").ok_or("no gesturetiming")?;
//! assert_eq!(timing.attr("CIRCLE"), Some("3.0"));
//! assert_eq!(timing.attr("STD_MOVE"), Some("0.27"));
//! assert!(merged.child("morphtimes").is_some());
//! # Ok(()) }
//! ```

pub mod asd;
pub mod avatar;
pub mod avatardef;
pub mod config;
pub mod gltf_export;
pub mod import;
pub mod nonmanuals;
pub mod skinning;
pub mod texture;
pub mod validate;
pub mod xml;

pub use avatar::{Avatar, LoadError};
pub use validate::{Report, validate};
