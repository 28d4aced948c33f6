//! The scenarios embedded in the binary (`manip scenarios`, `manip demo`).

/// A bundled scenario: its name and TOML text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BundledScenario {
    /// The name to run it by.
    pub name: &'static str,
    /// The scenario file.
    pub text: &'static str,
}

/// Every bundled scenario, in the order `manip demo` runs them.
pub const BUNDLED: [BundledScenario; 28] = [
    BundledScenario {
        name: "thesis-pi-corrected",
        text: include_str!("../scenarios/thesis-pi-corrected.toml"),
    },
    BundledScenario {
        name: "thesis-pi-code",
        text: include_str!("../scenarios/thesis-pi-code.toml"),
    },
    BundledScenario {
        name: "thesis-sd-v1",
        text: include_str!("../scenarios/thesis-sd-v1.toml"),
    },
    BundledScenario {
        name: "thesis-sd-v2",
        text: include_str!("../scenarios/thesis-sd-v2.toml"),
    },
    BundledScenario {
        name: "thesis-sd-v3",
        text: include_str!("../scenarios/thesis-sd-v3.toml"),
    },
    BundledScenario {
        name: "thesis-sd-v4",
        text: include_str!("../scenarios/thesis-sd-v4.toml"),
    },
    BundledScenario {
        name: "thesis-sd-v5",
        text: include_str!("../scenarios/thesis-sd-v5.toml"),
    },
    BundledScenario {
        name: "thesis-sd-v6",
        text: include_str!("../scenarios/thesis-sd-v6.toml"),
    },
    BundledScenario {
        name: "moving-obstacle-pi",
        text: include_str!("../scenarios/moving-obstacle-pi.toml"),
    },
    BundledScenario {
        name: "moving-obstacle-sd",
        text: include_str!("../scenarios/moving-obstacle-sd.toml"),
    },
    BundledScenario {
        name: "dual-arm",
        text: include_str!("../scenarios/dual-arm.toml"),
    },
    BundledScenario {
        name: "panda-sphere-sd",
        text: include_str!("../scenarios/panda-sphere-sd.toml"),
    },
    BundledScenario {
        name: "panda-sphere-pi",
        text: include_str!("../scenarios/panda-sphere-pi.toml"),
    },
    BundledScenario {
        name: "limits-pi",
        text: include_str!("../scenarios/limits-pi.toml"),
    },
    BundledScenario {
        name: "limits-qp",
        text: include_str!("../scenarios/limits-qp.toml"),
    },
    BundledScenario {
        name: "panda-sphere-qp",
        text: include_str!("../scenarios/panda-sphere-qp.toml"),
    },
    BundledScenario {
        name: "panda-table-qp",
        text: include_str!("../scenarios/panda-table-qp.toml"),
    },
    BundledScenario {
        name: "panda-self-qp",
        text: include_str!("../scenarios/panda-self-qp.toml"),
    },
    BundledScenario {
        name: "panda-self-pi",
        text: include_str!("../scenarios/panda-self-pi.toml"),
    },
    BundledScenario {
        name: "dual-panda-cross",
        text: include_str!("../scenarios/dual-panda-cross.toml"),
    },
    BundledScenario {
        name: "thesis-track-sliding-0",
        text: include_str!("../scenarios/thesis-track-sliding-0.toml"),
    },
    BundledScenario {
        name: "thesis-track-sliding-60",
        text: include_str!("../scenarios/thesis-track-sliding-60.toml"),
    },
    BundledScenario {
        name: "thesis-track-computed-torque-0",
        text: include_str!("../scenarios/thesis-track-computed-torque-0.toml"),
    },
    BundledScenario {
        name: "thesis-track-computed-torque-60",
        text: include_str!("../scenarios/thesis-track-computed-torque-60.toml"),
    },
    BundledScenario {
        name: "panda-track-computed-torque-exact",
        text: include_str!("../scenarios/panda-track-computed-torque-exact.toml"),
    },
    BundledScenario {
        name: "panda-track-computed-torque-uncertain",
        text: include_str!("../scenarios/panda-track-computed-torque-uncertain.toml"),
    },
    BundledScenario {
        name: "panda-track-sliding-exact",
        text: include_str!("../scenarios/panda-track-sliding-exact.toml"),
    },
    BundledScenario {
        name: "panda-track-sliding-uncertain",
        text: include_str!("../scenarios/panda-track-sliding-uncertain.toml"),
    },
];

/// The bundled scenario called `name`.
pub fn bundled(name: &str) -> Option<BundledScenario> {
    BUNDLED.iter().copied().find(|s| s.name == name)
}
