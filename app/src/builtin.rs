//! The built-in registry: the project's controller kinds and the scene tables its other modules
//! own (`[robustness]`, read by [`crate::robustness`]), and the [`Scene`] readers that use it.
//! It lives above the scene loader and those owners, so that the loader imports neither:
//! [`Scene::parse_with`] knows a table only through the [`Registry`] it is given.

use crate::robustness::RobustnessSpec;
use crate::scene::controller::{
    AraiPtpSpec, AraiStepSpec, AraiTrackSpec, HongAveragingSpec, HongVibrationSpec, LqrSpec,
    OpenLoopSpec, PdSpec, TrajectorySpec,
};
use crate::scene::{Registry, Scene, SceneError};
use std::path::Path;
use std::sync::OnceLock;

fn builtin() -> Registry {
    let mut r = Registry::empty();
    r.register::<OpenLoopSpec>("open_loop")
        .register::<PdSpec>("pd")
        .register::<AraiPtpSpec>("arai_ptp")
        .register::<AraiTrackSpec>("arai_track")
        .register::<AraiStepSpec>("arai_step")
        .register::<HongVibrationSpec>("hong_vibration")
        .register::<HongAveragingSpec>("hong_averaging")
        .register::<LqrSpec>("lqr")
        .register::<TrajectorySpec>("trajectory")
        .section::<RobustnessSpec>();
    r
}

impl Registry {
    /// The project's own kinds: `arai_ptp`, `arai_step`, `arai_track`, `hong_averaging`,
    /// `hong_vibration`, `lqr`, `open_loop`, `pd` and `trajectory`; and its one section,
    /// `[robustness]`.
    pub fn builtin() -> Self {
        static BUILTIN: OnceLock<Registry> = OnceLock::new();
        BUILTIN.get_or_init(builtin).clone()
    }
}

impl Default for Registry {
    fn default() -> Self {
        Registry::builtin()
    }
}

impl Scene {
    /// Loads a scene file, its controller one of the built-in kinds ([`Registry::builtin`]).
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        Scene::load_with(path, &Registry::builtin())
    }

    /// The embedded default scene ([`DEFAULT_SCENE`](crate::scene::DEFAULT_SCENE)), with the
    /// built-in kinds.
    pub fn default_scene() -> Scene {
        Scene::default_scene_with(&Registry::builtin())
    }

    /// Parses and checks a scene's text (`file` names it in messages, `dir` resolves relative
    /// paths inside it), its controller one of the built-in kinds ([`Registry::builtin`]).
    pub fn parse(file: &str, text: &str, dir: &Path) -> Result<Scene, SceneError> {
        Scene::parse_with(file, text, dir, &Registry::builtin())
    }
}
