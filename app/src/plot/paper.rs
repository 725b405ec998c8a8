//! The papers' figures a scene can name (`[output] figure`), each drawn as a [`PaperPlot`]
//! (`arai_fig8.png`).
//!
//! [`PaperPlot`]: super::PaperPlot

/// A figure of one of the two papers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PaperFigure {
    /// Arai Fig. 6(a): the step response of the passive joint under feedback (5).
    AraiFig6a,
    /// Arai Fig. 6(b): the same under feedback (8).
    AraiFig6b,
    /// Arai Fig. 7: (a) the tracked trajectory, (b) the desired one.
    AraiFig7,
    /// Arai Fig. 8: the stick diagram of a PTP move.
    AraiFig8,
    /// Hong Figs. 2, 4 and 9: (a) the full system's motion, (b) the averaged system's.
    HongFig2,
    HongFig4,
    HongFig9,
    /// Hong Figs. 7, 8 and 11: (a) joint 2's position, (b) joint 1's motion (the input).
    HongFig7,
    HongFig8,
    HongFig11,
    /// Hong Fig. 10: (b) the trajectory to a phase-plane target, (c) the amplitudes.
    HongFig10,
}

/// Every paper figure by its name (the scene key's value and the file's stem).
pub(crate) const PAPER_FIGURES: &[(&str, PaperFigure)] = &[
    ("arai_fig6a", PaperFigure::AraiFig6a),
    ("arai_fig6b", PaperFigure::AraiFig6b),
    ("arai_fig7", PaperFigure::AraiFig7),
    ("arai_fig8", PaperFigure::AraiFig8),
    ("hong_fig2", PaperFigure::HongFig2),
    ("hong_fig4", PaperFigure::HongFig4),
    ("hong_fig7", PaperFigure::HongFig7),
    ("hong_fig8", PaperFigure::HongFig8),
    ("hong_fig9", PaperFigure::HongFig9),
    ("hong_fig10", PaperFigure::HongFig10),
    ("hong_fig11", PaperFigure::HongFig11),
];

impl PaperFigure {
    pub(crate) fn parse(name: &str) -> Option<PaperFigure> {
        PAPER_FIGURES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, f)| *f)
    }

    pub fn name(self) -> &'static str {
        PAPER_FIGURES
            .iter()
            .find(|(_, f)| *f == self)
            .map_or("figure", |(n, _)| n)
    }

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
