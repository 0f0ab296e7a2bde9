//! Generated large descriptions, shared by the load-speed test and `benches/load.rs`.

/// A diff drive with `n` extra links hanging off the chassis by fixed joints, each with a
/// material (which the pre-pass removes) and a box.
pub fn big_urdf(n: usize) -> String {
    let mut s = String::from("<robot name=\"big\">\n  <link name=\"base\"/>\n");
    for side in ["left", "right"] {
        let y = if side == "left" { 0.2 } else { -0.2 };
        s.push_str(&format!(
            "  <link name=\"{side}_wheel\"><collision><origin rpy=\"1.5707963267948966 0 0\"/><geometry><cylinder radius=\"0.1\" length=\"0.02\"/></geometry></collision></link>\n  <joint name=\"{side}_joint\" type=\"continuous\"><origin xyz=\"0 {y} 0.1\"/><parent link=\"base\"/><child link=\"{side}_wheel\"/><axis xyz=\"0 1 0\"/></joint>\n"
        ));
    }
    for i in 0..n {
        s.push_str(&format!(
            "  <link name=\"extra_{i}\"><visual><geometry><box size=\"0.01 0.01 0.01\"/></geometry><material name=\"m{i}\"><color rgba=\"1 0 0 1\"/></material></visual></link>\n  <joint name=\"extra_joint_{i}\" type=\"fixed\"><origin xyz=\"0.001 0 0.2\"/><parent link=\"base\"/><child link=\"extra_{i}\"/></joint>\n"
        ));
    }
    s.push_str("</robot>\n");
    s
}

/// `n / 4` branches of four joints (fixed mount, revolute hip, continuous steer, wheel),
/// each copy placed by its own parameter.
pub fn big_yaml(n: usize) -> String {
    let b = n / 4;
    let mut s = String::from("name: big\nparameters:\n  r: 0.05\n");
    for i in 0..b {
        s.push_str(&format!("  a{i}: {}\n", 0.1 + i as f64 * 1e-4));
    }
    s.push_str("branches:\n");
    for i in 0..b {
        s.push_str(&format!(
            "  - name: leg{i}\n    joints:\n      - {{ name: mount{i}, type: fixed, dh: {{ alpha: 0, a: a{i}, d: 0, theta: {} }} }}\n      - {{ name: hip{i}, type: revolute, dh: {{ alpha: 0, a: 0.3, d: 0, theta: 0 }}, limits: {{ lower: -1, upper: 1 }} }}\n      - {{ name: steer{i}, type: continuous, dh: {{ alpha: pi/2, a: 0.05, d: -0.1, theta: 0 }} }}\n      - {{ name: wheel{i}, type: continuous, wheel: {{ radius: r }} }}\n",
            i as f64 * 1e-3
        ));
    }
    s
}
