//! The captions of the papers' figures a scene can name (`[output] figure`, the names in
//! `scene::figure`), each drawn as a [`PaperPlot`] (`arai_fig8.png`).
//!
//! [`PaperPlot`]: super::PaperPlot

use crate::scene::PaperFigure;

impl PaperFigure {
    /// The paper's caption.
    pub(super) fn caption(self) -> &'static str {
        use PaperFigure::*;
        match self {
            AraiFig6a => "Arai & Tachi Fig. 6(a): step response of the passive joint, feedback (5)",
            AraiFig6b => "Arai & Tachi Fig. 6(b): step response of the passive joint, feedback (8)",
            AraiFig7 => "Arai & Tachi Fig. 7: trajectory tracking of the passive joint",
            AraiFig8 => "Arai & Tachi Fig. 8: PTP control of the manipulator",
            HongFig2 => "Hong Fig. 2: full (30) and averaged (32) trajectories",
            HongFig4 => "Hong Fig. 4: the input frequency is not fast enough",
            HongFig9 => "Hong Fig. 9: full (37) and averaged (38) trajectories, passive joint",
            HongFig7 => "Hong Fig. 7: steering a free joint by Pattern #1 (simulation)",
            HongFig8 => "Hong Fig. 8: vibrational control of a free joint",
            HongFig10 => "Hong Fig. 10: trajectory compensation for a passive joint",
            HongFig11 => "Hong Fig. 11: vibrational control of a passive joint",
        }
    }
}
