//! The joint-1 actuator: the controller's torque, clipped at the amplifier's limit.

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuator {
    pub torque_limit: f64,
}

impl Actuator {
    pub fn apply(&self, torque: f64) -> f64 {
        torque.clamp(-self.torque_limit, self.torque_limit)
    }
}
