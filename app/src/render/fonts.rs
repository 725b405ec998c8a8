//! egui's fonts: the bundled DejaVu Sans for every family (egui 0.38 ships none by default).

use std::sync::Arc;

pub(crate) fn install(ctx: &egui::Context) {
    let mut fonts = egui::FontDefinitions::empty();
    let bytes: &'static [u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
    fonts.font_data.insert(
        "dejavu".into(),
        Arc::new(egui::FontData::from_static(bytes)),
    );
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts.families.insert(family, vec!["dejavu".into()]);
    }
    ctx.set_fonts(fonts);
}
