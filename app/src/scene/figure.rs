//! The names of the papers' figures a scene may ask for (`[output] figure`): the key's values,
//! data of the scene file. [`crate::plot`] draws each.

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
    /// Hong Fig. 4: as [`PaperFigure::HongFig2`].
    HongFig4,
    /// Hong Fig. 9: as [`PaperFigure::HongFig2`].
    HongFig9,
    /// Hong Figs. 7, 8 and 11: (a) joint 2's position, (b) joint 1's motion (the input).
    HongFig7,
    /// Hong Fig. 8: as [`PaperFigure::HongFig7`].
    HongFig8,
    /// Hong Fig. 11: as [`PaperFigure::HongFig7`].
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

    /// The figure's name: the scene key's value and the file's stem (`arai_fig8`).
    pub fn name(self) -> &'static str {
        PAPER_FIGURES
            .iter()
            .find(|(_, f)| *f == self)
            .map_or("figure", |(n, _)| n)
    }
}
