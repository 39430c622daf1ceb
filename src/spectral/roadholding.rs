//! Tyre load and suspension travel: road holding and road friendliness of the half-car.
//!
//! Per unit road input U at the front wheel (the rear sees U e^(-i omega T)), with the receptance
//! H of the half-car: dynamic tyre forces F_f = (k_tf + i omega c_tf)(1 - H_zf) and
//! F_r = (k_tr + i omega c_tr)(e^(-i omega T) - H_zr) (N/m); suspension travel
//! D_f = H_zb + a H_theta - H_zf and D_r = H_zb - b H_theta - H_zr (m/m). Their RMS values on a
//! road come from [`super::ride`]. The static wheel loads split the body's weight by the lever
//! rule; the dynamic load coefficient DLC = sigma_F / W, and with a Gaussian tyre force the
//! probability that a wheel leaves the road (its total load below zero) is Phi(-1/DLC).

use super::vehicle::Vehicle;
use serde::ser::SerializeMap;
use serde::Serialize;
use std::borrow::Cow;
use std::f64::consts::SQRT_2;
use utoipa::openapi::schema::{AdditionalProperties, ObjectBuilder, Type};
use utoipa::openapi::{Ref, RefOr, Schema};
use utoipa::PartialSchema;
use utoipa::ToSchema;

/// Standard gravity (m/s^2), ISO 80000-3.
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

/// The static wheel loads (front, rear) in N: W_f = m_b g b/L + m_uf g, W_r = m_b g a/L + m_ur g.
pub fn static_loads_n(v: &Vehicle) -> (f64, f64) {
    let g = STANDARD_GRAVITY_M_S2;
    let (a, b, l) = (v.cg_to_front_axle_m, v.cg_to_rear_axle_m, v.wheelbase_m());
    (
        v.body_mass_kg * g * b / l + v.front.unsprung_mass_kg * g,
        v.body_mass_kg * g * a / l + v.rear.unsprung_mass_kg * g,
    )
}

/// Phi(-1/DLC), the probability that a Gaussian tyre force of RMS DLC W about the static load W
/// falls below zero: 0 for DLC = 0, rising to 1/2 as DLC grows; NaN for a NaN.
///
/// Written as erfc(1/(DLC sqrt 2))/2. The standard library has no erfc, and 1 - erf(x) loses
/// every digit in the tail where a smooth road puts it (Phi(-10) ~ 7.6e-24); `libm` (the
/// rust-lang port of musl's libm) gives erfc to about an ulp there.
pub fn contact_loss_probability(dlc: f64) -> f64 {
    0.5 * libm::erfc(1.0 / (dlc * SQRT_2))
}

/// One axle's tyre load (JSON `tyre_load.front` / `.rear`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, ToSchema)]
pub struct AxleLoad {
    /// sigma_F, the RMS of the dynamic tyre force (N).
    pub dynamic_force_rms_n: f64,
    /// W, the static wheel load (N, g = 9.80665 m/s^2).
    pub static_load_n: f64,
    /// Dynamic load coefficient sigma_F / W.
    pub dlc: f64,
    /// Phi(-1/DLC): the share of time the wheel would leave the road (Gaussian tyre force).
    pub contact_loss_probability: f64,
    /// E[(F/W)^4] = 1 + 6 DLC^2 + 3 DLC^4: the fourth-power road stress of the wheel relative
    /// to its static load alone (Gaussian load); vehicles on axles only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub road_stress_factor: Option<f64>,
}

impl AxleLoad {
    /// The figures from the force RMS and the static load.
    pub fn new(dynamic_force_rms_n: f64, static_load_n: f64) -> Self {
        let dlc = dynamic_force_rms_n / static_load_n;
        Self {
            dynamic_force_rms_n,
            static_load_n,
            dlc,
            contact_loss_probability: contact_loss_probability(dlc),
            road_stress_factor: None,
        }
    }

    /// The figures with the road stress factor.
    pub fn with_road_stress(self) -> Self {
        Self {
            road_stress_factor: Some(road_stress_factor(self.dlc)),
            ..self
        }
    }
}

/// E[(F/W)^4] for a Gaussian tyre force F of mean W and RMS DLC W: 1 + 6 DLC^2 + 3 DLC^4 (the
/// fourth moment of a normal variable about zero over W^4), the fourth-power law's stress factor.
pub fn road_stress_factor(dlc: f64) -> f64 {
    let d2 = dlc * dlc;
    1.0 + 6.0 * d2 + 3.0 * d2 * d2
}

/// The tyre load of every wheel (JSON `tyre_load`), in wheel order: `front`, `rear` for the
/// half-car, `axle_1_left`, `axle_1_right`, ... for a vehicle on axles.
#[derive(Debug, Clone, PartialEq)]
pub struct TyreLoad(pub Vec<(String, AxleLoad)>);

/// The RMS suspension travel of every wheel (m; JSON `suspension_travel_rms_m`), in wheel order.
#[derive(Debug, Clone, PartialEq)]
pub struct SuspensionTravel(pub Vec<(String, f64)>);

/// A wheel-keyed JSON object in wheel order.
fn serialize_wheels<S: serde::Serializer, T: Serialize>(
    s: S,
    items: &[(String, T)],
) -> Result<S::Ok, S::Error> {
    let mut map = s.serialize_map(Some(items.len()))?;
    for (name, v) in items {
        map.serialize_entry(name, v)?;
    }
    map.end()
}

impl TyreLoad {
    /// The wheel named `name`.
    pub fn get(&self, name: &str) -> Option<&AxleLoad> {
        self.0.iter().find(|(n, _)| n == name).map(|(_, l)| l)
    }
    /// The front axle's load: the half-car's front wheel, or on axles the first axle's wheel
    /// with the larger DLC.
    pub fn front(&self) -> &AxleLoad {
        self.end(true)
    }
    /// The rear axle's load: the half-car's rear wheel, or the last axle's wheel with the larger DLC.
    pub fn rear(&self) -> &AxleLoad {
        self.end(false)
    }
    fn end(&self, front: bool) -> &AxleLoad {
        let w = &self.0;
        if w.len() <= 2 {
            return &w[if front { 0 } else { w.len() - 1 }].1;
        }
        let pair = if front { &w[..2] } else { &w[w.len() - 2..] };
        if pair[1].1.dlc > pair[0].1.dlc {
            &pair[1].1
        } else {
            &pair[0].1
        }
    }
}

impl SuspensionTravel {
    /// The wheel named `name`.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.0.iter().find(|(n, _)| n == name).map(|&(_, t)| t)
    }
    pub fn front(&self) -> f64 {
        self.0[0].1
    }
    pub fn rear(&self) -> f64 {
        self.0[self.0.len() - 1].1
    }
}

impl Serialize for TyreLoad {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        serialize_wheels(s, &self.0)
    }
}

impl Serialize for SuspensionTravel {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        serialize_wheels(s, &self.0)
    }
}

const WHEEL_KEYS: &str = "Keyed by wheel: `front` and `rear` for the half-car; `axle_1_left`, \
                          `axle_1_right`, `axle_2_left`, ... for a vehicle on axles.";

impl PartialSchema for TyreLoad {
    fn schema() -> RefOr<Schema> {
        ObjectBuilder::new()
            .description(Some(WHEEL_KEYS))
            .additional_properties(Some(AdditionalProperties::RefOr(RefOr::Ref(
                Ref::from_schema_name(AxleLoad::name()),
            ))))
            .into()
    }
}

impl utoipa::ToSchema for TyreLoad {
    fn name() -> Cow<'static, str> {
        Cow::Borrowed("TyreLoad")
    }
    fn schemas(schemas: &mut Vec<(String, RefOr<Schema>)>) {
        schemas.push((AxleLoad::name().into_owned(), AxleLoad::schema()));
    }
}

impl PartialSchema for SuspensionTravel {
    fn schema() -> RefOr<Schema> {
        ObjectBuilder::new()
            .description(Some(WHEEL_KEYS))
            .additional_properties(Some(AdditionalProperties::RefOr(RefOr::T(Schema::Object(
                ObjectBuilder::new().schema_type(Type::Number).build(),
            )))))
            .into()
    }
}

impl utoipa::ToSchema for SuspensionTravel {
    fn name() -> Cow<'static, str> {
        Cow::Borrowed("SuspensionTravel")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::close::assert_close;

    #[test]
    fn contact_loss_is_the_gaussian_lower_tail() {
        // Phi(-1) = 0.158655253931457, Phi(-2) = 0.0227501319481792, Phi(-10) = 7.61985302416e-24
        // (tables of the normal distribution; scipy.stats.norm.cdf gives the same).
        assert_close(
            "Phi(-1)",
            contact_loss_probability(1.0),
            0.158655253931457,
            1e-14,
            0.0,
        );
        assert_close(
            "Phi(-2)",
            contact_loss_probability(0.5),
            0.0227501319481792,
            1e-14,
            0.0,
        );
        assert_close(
            "Phi(-10)",
            contact_loss_probability(0.1),
            7.61985302416e-24,
            1e-10,
            0.0,
        );
        assert_eq!(contact_loss_probability(0.0), 0.0);
        assert_close(
            "Phi(0)",
            contact_loss_probability(f64::INFINITY),
            0.5,
            0.0,
            0.0,
        );
        let mut last = 0.0;
        for i in 1..=2000 {
            let p = contact_loss_probability(i as f64 * 0.005);
            assert!(
                (0.0..=1.0).contains(&p) && p >= last,
                "DLC {}: {p}",
                i as f64 * 0.005
            );
            last = p;
        }
    }

    #[test]
    fn static_loads_carry_the_whole_weight() {
        let v = Vehicle::default();
        let (wf, wr) = static_loads_n(&v);
        let g = STANDARD_GRAVITY_M_S2;
        // 750 kg at 1.4/2.4 on the front, 1.0/2.4 on the rear, plus 30 kg per wheel.
        assert_close("W_f", wf, (750.0 * 1.4 / 2.4 + 30.0) * g, 1e-15, 0.0);
        assert_close("W_r", wr, (750.0 * 1.0 / 2.4 + 30.0) * g, 1e-15, 0.0);
        assert_close("sum", wf + wr, 810.0 * g, 1e-15, 0.0);
    }
}
