//! `kind = "external"`: the controller of a scene that has no `[controller]` table, the
//! caller's (`underarm.run(scene, controller=f)`, `Sim`, the Gymnasium environments).

use underarm::scene::{ControllerSettings, Refusal, Refused, Scene};
use underarm_control::Controller;

/// The `[controller]` the bindings give a scene that has none (no keys).
#[derive(serde::Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub struct External {}

/// The table appended to a scene's text that has no `[controller]`.
pub const TABLE: &str = "\n[controller]\nkind = \"external\"\n";

impl ControllerSettings for External {
    fn build(&self, _: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        let message = "the scene has no [controller] table: give it one, or pass the \
                       controller (underarm.run(scene, controller=f))";
        Err(Refusal::new(
            None,
            Refused {
                code: "no_controller",
                message: message.into(),
            },
        ))
    }
}
