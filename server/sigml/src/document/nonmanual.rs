//! The non-manual part (`sign_nonmanual`, sigml.md §4): seven tiers running in parallel
//! with each other and with the manual part.

use super::vocabulary::vocabulary;

/// All tiers of a sign; `None` = tier absent. Tiers are written in this (fixed) order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Nonmanual {
    pub shoulder: Option<Tier<ShoulderMovement>>,
    pub body: Option<Tier<BodyMovement>>,
    pub head: Option<Tier<HeadMovement>>,
    pub eyegaze: Option<Tier<EyeGaze>>,
    pub facialexpr: Option<Tier<FacialItem>>,
    pub mouthing: Option<Tier<MouthingItem>>,
    pub extra: Option<Tier<ExtraMovement>>,
    /// A `sign_nonmanual` element was present even though it has no tiers (so that an
    /// empty `<sign_nonmanual/>` is written back).
    pub present_but_empty: bool,
}

impl Nonmanual {
    /// `true` when no tier is given.
    pub fn is_empty(&self) -> bool {
        self.shoulder.is_none()
            && self.body.is_none()
            && self.head.is_none()
            && self.eyegaze.is_none()
            && self.facialexpr.is_none()
            && self.mouthing.is_none()
            && self.extra.is_none()
    }
}

/// One tier: items in sequence, each step a single item or several simultaneous items
/// (`*_par`), optionally preceded by a return to neutral.
#[derive(Debug, Clone, PartialEq)]
pub struct Tier<T> {
    pub steps: Vec<TierStep<T>>,
    /// Start a little after / before the manual part; `None` = aligned.
    pub presynchronization: Option<PreSync>,
    /// Outlast / finish before the manual part; `None` = aligned.
    pub postsynchronization: Option<PostSync>,
    /// (`mouthing_tier` only) stretch the mouth picture to the manual part's duration.
    pub fitpicturetomanual: bool,
}

impl<T> Tier<T> {
    /// A tier of one step holding `items` simultaneously.
    pub fn simultaneous(items: Vec<T>) -> Self {
        Self {
            steps: vec![TierStep {
                neutral_before: false,
                items,
            }],
            presynchronization: None,
            postsynchronization: None,
            fitpicturetomanual: false,
        }
    }
}

/// One step of a tier.
#[derive(Debug, Clone, PartialEq)]
pub struct TierStep<T> {
    /// A `<neutral/>` precedes this step: return to neutral in between.
    pub neutral_before: bool,
    /// One item, or (two or more) simultaneous items.
    pub items: Vec<T>,
}

/// An item of `facialexpr_tier`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FacialItem {
    Eyebrows(EyebrowMovement),
    Eyelids(EyelidMovement),
    Nose(NoseMovement),
}

/// An item of `mouthing_tier`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum MouthingItem {
    Gesture(MouthGesture),
    Picture(MouthPicture),
    Meta(MouthMetaType),
}

/// `extra_movement/@movement`: free text, by intention a letter and two digits (`X05`);
/// avatars also define compound codes (`OAQ`, `RHQ`, …).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct ExtraMovement(pub String);

/// A mouth picture: a SAMPA transcription of the mouthed word (sigml.md §4.3).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct MouthPicture {
    pub sampa: String,
}

impl MouthPicture {
    /// The phonemes as the animator splits them: characters joined with `_` form one
    /// phoneme (kept with its `_`, as avatars name them: `d_Z`), `:` and `~` attach to the
    /// phoneme before, `=` to the one after, and the stress marks `"` and `%` are dropped.
    ///
    /// ```
    /// use signcast_sigml::document::MouthPicture;
    /// let p = MouthPicture { sampa: "\"d_Za:%=n".into() };
    /// assert_eq!(p.phonemes(), ["d_Z", "a:", "=n"]);
    /// ```
    pub fn phonemes(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        let mut prefix = String::new();
        let mut join_next = false;
        for c in self.sampa.chars() {
            match c {
                '"' | '%' => {}
                '_' => join_next = true,
                ':' | '~' => match out.last_mut() {
                    Some(last) => last.push(c),
                    None => prefix.push(c),
                },
                '=' => prefix.push(c),
                c if c.is_whitespace() => join_next = false,
                c => {
                    match out.last_mut() {
                        Some(last) if join_next => {
                            last.push('_');
                            last.push(c);
                        }
                        _ => {
                            let mut p = std::mem::take(&mut prefix);
                            p.push(c);
                            out.push(p);
                        }
                    }
                    join_next = false;
                }
            }
        }
        out
    }
}

vocabulary! {
    /// Shoulder movement code (sigml.md §4.4).
    ShoulderMovement {
        /// left shoulder raised
        LeftShoulderRaised = "UL" | "UL_left_shoulder_raised",
        /// right shoulder raised
        RightShoulderRaised = "UR" | "UR_right_shoulder_raised",
        /// both shoulders raised
        BothShouldersRaised = "UB" | "UB_both_shoulders_raised",
        /// left shoulder hunched forward
        LeftShoulderHunchedForward = "HL" | "HL_left_shoulder_hunched_forward",
        /// right shoulder hunched forward
        RightShoulderHunchedForward = "HR" | "HR_right_shoulder_hunched_forward",
        /// both shoulders hunched forward
        BothShouldersHunchedForward = "HB" | "HB_both_shoulders_hunched_forward",
        /// left shoulder shrugging up and down
        LeftShoulderShruggingUpAndDown = "SL" | "SL_left_shoulder_shrugging_up_and_down",
        /// right shoulder shrugging up and down
        RightShoulderShruggingUpAndDown = "SR" | "SR_right_shoulder_shrugging_up_and_down",
        /// both shoulders shrugging up and down
        BothShouldersShruggingUpAndDown = "SB" | "SB_both_shoulders_shrugging_up_and_down",
    }
}

vocabulary! {
    /// Body movement code.
    BodyMovement {
        /// rotated left
        RotatedLeft = "RL" | "RL_rotated_left",
        /// rotated right
        RotatedRight = "RR" | "RR_rotated_right",
        /// tilted left
        TiltedLeft = "TL" | "TL_tilted_left",
        /// tilted right
        TiltedRight = "TR" | "TR_tilted_right",
        /// tilted forwards
        TiltedForwards = "TF" | "TF_tilted_forwards",
        /// tilted backwards
        TiltedBackwards = "TB" | "TB_tilted_backwards",
        /// sigh
        Sigh = "SI" | "SI_sigh",
        /// heave
        Heave = "HE" | "HE_heave",
        /// straight
        Straight = "ST" | "ST_straight",
        /// round
        Round = "RD" | "RD_round",
    }
}

vocabulary! {
    /// Head movement code.
    HeadMovement {
        /// nodding up and down
        NoddingUpAndDown = "NO" | "NO_nodding_up_and_down",
        /// shaking left and right
        ShakingLeftAndRight = "SH" | "SH_shaking_left_and_right",
        /// turned right
        TurnedRight = "SR" | "SR_turned_right",
        /// turned left
        TurnedLeft = "SL" | "SL_turned_left",
        /// tilted right
        TiltedRight = "TR" | "TR_tilted_right",
        /// tilted left
        TiltedLeft = "TL" | "TL_tilted_left",
        /// tilted forward
        TiltedForward = "NF" | "NF_tilted_forward",
        /// tilted back
        TiltedBack = "NB" | "NB_tilted_back",
        /// pushed forward
        PushedForward = "PF" | "PF_pushed_forward",
        /// pushed backward
        PushedBackward = "PB" | "PB_pushed_backward",
        /// head movement linked to eye gaze
        HeadMovementLinkedToEyeGaze = "LI" | "LI_head_movement_linked_to_eye_gaze",
        /// extension (avatar-defined, not in the DTD)
        Nd = "ND",
        /// extension (avatar-defined, not in the DTD)
        Nu = "NU",
    }
}

vocabulary! {
    /// Eye gaze direction code.
    EyeGaze {
        /// towards addressee
        TowardsAddressee = "AD" | "AD_towards_addressee",
        /// far
        Far = "FR" | "FR_far",
        /// towards the signer s own hands
        TowardsTheSignerSOwnHands = "HD" | "HD_towards_the_signer_s_own_hands",
        /// towards the signer s own dominant hand
        TowardsTheSignerSOwnDominantHand = "HI" | "HI_towards_the_signer_s_own_dominant_hand",
        /// towards the signer s own non dominant hand
        TowardsTheSignerSOwnNonDominantHand = "HC" | "HC_towards_the_signer_s_own_non_dominant_hand",
        /// up
        Up = "UP" | "UP_up",
        /// down
        Down = "DN" | "DN_down",
        /// left
        Left = "LE" | "LE_left",
        /// right
        Right = "RI" | "RI_right",
        /// no target unfocussed
        NoTargetUnfocussed = "NO" | "NO_no_target_unfocussed",
        /// rolling eyes
        RollingEyes = "RO" | "RO_rolling_eyes",
        /// left up
        LeftUp = "LU" | "LU_left_up",
        /// left down
        LeftDown = "LD" | "LD_left_down",
        /// right up
        RightUp = "RU" | "RU_right_up",
        /// right down
        RightDown = "RD" | "RD_right_down",
    }
}

vocabulary! {
    /// Eyebrow movement code.
    EyebrowMovement {
        /// both eyebrows raised
        BothEyebrowsRaised = "RB" | "RB_both_eyebrows_raised",
        /// right eyebrow raised
        RightEyebrowRaised = "RR" | "RR_right_eyebrow_raised",
        /// left eyebrow raised
        LeftEyebrowRaised = "RL" | "RL_left_eyebrow_raised",
        /// eye brows furrowed
        EyeBrowsFurrowed = "FU" | "FU_eye_brows_furrowed",
    }
}

vocabulary! {
    /// Eyelid movement code.
    EyelidMovement {
        /// wide open eyelids
        WideOpenEyelids = "WB" | "WB_wide_open_eyelids",
        /// wide open right eyelid
        WideOpenRightEyelid = "WR" | "WR_wide_open_right_eyelid",
        /// wide open left eyelid
        WideOpenLeftEyelid = "WL" | "WL_wide_open_left_eyelid",
        /// narrowed almost closed eyelids slits
        NarrowedAlmostClosedEyelidsSlits = "SB" | "SB_narrowed_almost_closed_eyelids_slits",
        /// narrowed almost closed right eyelid
        NarrowedAlmostClosedRightEyelid = "SR" | "SR_narrowed_almost_closed_right_eyelid",
        /// narrowed almost closed left eyelid
        NarrowedAlmostClosedLeftEyelid = "SL" | "SL_narrowed_almost_closed_left_eyelid",
        /// closed eyelids
        ClosedEyelids = "CB" | "CB_closed_eyelids",
        /// closed right eyelid
        ClosedRightEyelid = "CR" | "CR_closed_right_eyelid",
        /// closed left eyelid
        ClosedLeftEyelid = "CL" | "CL_closed_left_eyelid",
        /// tightly shut eyelids
        TightlyShutEyelids = "TB" | "TB_tightly_shut_eyelids",
        /// tightly shut right eyelid
        TightlyShutRightEyelid = "TR" | "TR_tightly_shut_right_eyelid",
        /// tightly shut left eyelid
        TightlyShutLeftEyelid = "TL" | "TL_tightly_shut_left_eyelid",
        /// eye blink at the very end of a sign
        EyeBlinkAtTheVeryEndOfASign = "BB" | "BB_eye_blink_at_the_very_end_of_a_sign",
    }
}

vocabulary! {
    /// Nose movement code.
    NoseMovement {
        /// wrinkled nose
        WrinkledNose = "WR" | "WR_wrinkled_nose",
        /// twitching nose
        TwitchingNose = "TW" | "TW_twitching_nose",
        /// widened nostrils
        WidenedNostrils = "WI" | "WI_widened_nostrils",
    }
}

vocabulary! {
    /// Mouth gesture code: D = teeth, J = jaw, L = lips, C = cheeks, T = tongue.
    MouthGesture {
        /// eee sss
        D01 = "D01" | "D01_eee_sss",
        /// f
        D02 = "D02" | "D02_f",
        /// ef
        D03 = "D03" | "D03_ef",
        /// af
        D04 = "D04" | "D04_af",
        /// clattering teeth
        D05 = "D05" | "D05_clattering_teeth",
        /// clattering teeth with raised upper lip
        D06 = "D06" | "D06_clattering_teeth_with_raised_upper_lip",
        /// one bite resulting in closed teeth
        D07 = "D07" | "D07_one_bite_resulting_in_closed_teeth",
        /// one bite lips stretched teeth visible
        D08 = "D08" | "D08_one_bite_lips_stretched_teeth_visible",
        /// teeth on lower lip open almost close tongue behind upper teeth
        D09 = "D09" | "D09_teeth_on_lower_lip_open_almost_close_tongue_behind_upper_teeth",
        /// lower jaw moves sideways left and right
        J01 = "J01" | "J01_lower_jaw_moves_sideways_left_and_right",
        /// lower jaw chews mouth remains closed
        J02 = "J02" | "J02_lower_jaw_chews_mouth_remains_closed",
        /// mouth open jaw forward teeth visible
        J03 = "J03" | "J03_mouth_open_jaw_forward_teeth_visible",
        /// mouth open jaw gagaga at pharynx
        J04 = "J04" | "J04_mouth_open_jaw_gagaga_at_pharynx",
        /// sh
        L01 = "L01" | "L01_sh",
        /// prrr
        L02 = "L02" | "L02_prrr",
        /// pr
        L03 = "L03" | "L03_pr",
        /// pursed lips
        L04 = "L04" | "L04_pursed_lips",
        /// o oa open o
        L05 = "L05" | "L05_o_oa_open_o",
        /// ooo closed o
        L06 = "L06" | "L06_ooo_closed_o",
        /// oa
        L07 = "L07" | "L07_oa",
        /// boam
        L08 = "L08" | "L08_boam",
        /// bam
        L09 = "L09" | "L09_bam",
        /// boa
        L10 = "L10" | "L10_boa",
        /// ba
        L11 = "L11" | "L11_ba",
        /// bee
        L12 = "L12" | "L12_bee",
        /// pi
        L13 = "L13" | "L13_pi",
        /// pch
        L14 = "L14" | "L14_pch",
        /// bsss bee
        L15 = "L15" | "L15_bsss_bee",
        /// pf
        L16 = "L16" | "L16_pf",
        /// p
        L17 = "L17" | "L17_p",
        /// p p p
        L18 = "L18" | "L18_p_p_p",
        /// phh
        L19 = "L19" | "L19_phh",
        /// phh
        L20 = "L20" | "L20_phh",
        /// ph
        L21 = "L21" | "L21_ph",
        /// ph
        L22 = "L22" | "L22_ph",
        /// mmm
        L23 = "L23" | "L23_mmm",
        /// mmm while holding breath
        L24 = "L24" | "L24_mmm_while_holding_breath",
        /// m m m
        L25 = "L25" | "L25_m_m_m",
        /// one side of upper lip raised
        L26 = "L26" | "L26_one_side_of_upper_lip_raised",
        /// mouth slightly open tongue to upper close lips hidden
        L27 = "L27" | "L27_mouth_slightly_open_tongue_to_upper_close_lips_hidden",
        /// tongue on upper lip close mouth lips hidden
        L28 = "L28" | "L28_tongue_on_upper_lip_close_mouth_lips_hidden",
        /// lips closed hidden mouth corners curved down
        L29 = "L29" | "L29_lips_closed_hidden_mouth_corners_curved_down",
        /// lips pursed curved down
        L30 = "L30" | "L30_lips_pursed_curved_down",
        /// lips closed corners of mouth curved down
        L31 = "L31" | "L31_lips_closed_corners_of_mouth_curved_down",
        /// mouth slightly open blow lips vibrate initially
        L32 = "L32" | "L32_mouth_slightly_open_blow_lips_vibrate_initially",
        /// mouth open close sh with teeth showing
        L33 = "L33" | "L33_mouth_open_close_sh_with_teeth_showing",
        /// lips closed stretched strongly
        L34 = "L34" | "L34_lips_closed_stretched_strongly",
        /// blow out air through slightly open lips
        L35 = "L35" | "L35_blow_out_air_through_slightly_open_lips",
        /// puffed cheeks
        C01 = "C01" | "C01_puffed_cheeks",
        /// cheeks and lip area puffed
        C02 = "C02" | "C02_cheeks_and_lip_area_puffed",
        /// gradually puffing cheeks
        C03 = "C03" | "C03_gradually_puffing_cheeks",
        /// one cheek puffed
        C04 = "C04" | "C04_one_cheek_puffed",
        /// one cheek puffed while briefly blowing out air
        C05 = "C05" | "C05_one_cheek_puffed_while_briefly_blowing_out_air",
        /// one cheek puffed briefly blowing air cheek pushed
        C06 = "C06" | "C06_one_cheek_puffed_briefly_blowing_air_cheek_pushed",
        /// cheeks sucked in
        C07 = "C07" | "C07_cheeks_sucked_in",
        /// cheeks sucked in sucking in air
        C08 = "C08" | "C08_cheeks_sucked_in_sucking_in_air",
        /// tongue pushed visibly into cheek
        C09 = "C09" | "C09_tongue_pushed_visibly_into_cheek",
        /// tongue repeatedly pushes into cheek
        C10 = "C10" | "C10_tongue_repeatedly_pushes_into_cheek",
        /// one cheek puffed blow out briefly at corner several times
        C11 = "C11" | "C11_one_cheek_puffed_blow_out_briefly_at_corner_several_times",
        /// lips closed tongue pushed behind lower lip
        C12 = "C12" | "C12_lips_closed_tongue_pushed_behind_lower_lip",
        /// cheeks slightly in jaw down blow closed lips several times
        C13 = "C13" | "C13_cheeks_slightly_in_jaw_down_blow_closed_lips_several_times",
        /// l
        T01 = "T01" | "T01_l",
        /// tip of tongue slightly protruding
        T02 = "T02" | "T02_tip_of_tongue_slightly_protruding",
        /// l l l
        T03 = "T03" | "T03_l_l_l",
        /// tongue sticks out briefly
        T04 = "T04" | "T04_tongue_sticks_out_briefly",
        /// a
        T05 = "T05" | "T05_a",
        /// tongue sticking out repeatedly
        T06 = "T06" | "T06_tongue_sticking_out_repeatedly",
        /// lalala
        T07 = "T07" | "T07_lalala",
        /// alalal
        T08 = "T08" | "T08_alalal",
        /// als
        T09 = "T09" | "T09_als",
        /// lf
        T10 = "T10" | "T10_lf",
        /// laf
        T11 = "T11" | "T11_laf",
        /// tip of tongue touches one corner of the mouth
        T12 = "T12" | "T12_tip_of_tongue_touches_one_corner_of_the_mouth",
        /// tongue tip between lower lip lower teeth middle tongue showing
        T13 = "T13" | "T13_tongue_tip_between_lower_lip_lower_teeth_middle_tongue_showing",
        /// tip of tongue is protruded and moving sidewards
        T14 = "T14" | "T14_tip_of_tongue_is_protruded_and_moving_sidewards",
        /// oval circling movement of tongue in open mouth
        T15 = "T15" | "T15_oval_circling_movement_of_tongue_in_open_mouth",
        /// lips pursed with tip of tongue protruding
        T16 = "T16" | "T16_lips_pursed_with_tip_of_tongue_protruding",
        /// mouth open tongue protrudes briefly
        T17 = "T17" | "T17_mouth_open_tongue_protrudes_briefly",
    }
}

vocabulary! {
    /// When a tier starts relative to the manual part.
    PreSync {
        SlightDelay = "slight_delay",
        StartSlightlyAhead = "start_slightly_ahead",
    }
}

vocabulary! {
    /// When a tier ends relative to the manual part.
    PostSync {
        LastsLonger = "lasts_longer",
        EndsBefore = "ends_before",
    }
}

vocabulary! {
    /// Mouth meta instruction.
    MouthMetaType {
        HoldPrevious = "holdprevious",
        StretchPrevious = "stretchprevious",
    }
}
