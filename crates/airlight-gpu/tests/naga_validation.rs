//! Every WGSL module and every variant the host can build, validated by naga
//! on the CPU with exactly the capabilities the device gets (none beyond core
//! WGSL: a stray f64 fails), and written through the SPIR-V, MSL, HLSL and
//! GLSL back ends.

use std::collections::BTreeSet;

use airlight_gpu::shader::{self, compose, SeriesParams, Variant, MODULES};

/// Modules that call functions another module provides (the variant supplies
/// it), validated with a stand-in.
fn context(name: &str) -> &'static [&'static str] {
    match name {
        // the frame's modules read tables from the scene buffer (intersect.wgsl)
        "window" => &["phase_hg", "profile_cos_power", "profile_cone", "profile_table"],
        "airlight" => &[
            "phase_hg",
            "profile_cos_power",
            "profile_cone",
            "profile_table",
            "table_eval",
        ],
        "table" | "profile_table" => &["table_eval"],
        "eval_entry" => &["closed_form"],
        "frame_entry" => &["closed_form"],
        "segment_entry" => &["closed_form", "window_closed"],
        "airlight_api" => &["closed_form"],
        _ => &[],
    }
}

fn header() -> String {
    let v = Variant {
        entry: shader::Entry::Eval,
        phase: shader::PhaseKind::Hg,
        cos_power: true,
        cos_power_int: false,
        cone: true,
        tabulated: true,
        series: SeriesParams::for_tolerance(1e-6),
    };
    v.header()
}

#[test]
fn every_module_file_is_registered_and_validates() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/shaders");
    let mut files = BTreeSet::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().map(|x| x == "wgsl").unwrap_or(false) {
            files.insert(p.file_stem().unwrap().to_string_lossy().into_owned());
        }
    }
    assert!(!files.is_empty(), "no .wgsl file found in {}", dir.display());
    let registered: BTreeSet<String> = MODULES.iter().map(|m| m.name.to_string()).collect();
    assert_eq!(files, registered, "src/shaders and shader::MODULES disagree");
    let h = header();
    for m in MODULES {
        // the file on disk is the one compiled in
        let disk = std::fs::read_to_string(dir.join(format!("{}.wgsl", m.name))).unwrap();
        assert_eq!(disk, m.source, "{}", m.name);
        let mut roots = vec![m.name];
        roots.extend_from_slice(context(m.name));
        let mut hdr = if m.name == "airlight" || m.name == "window" {
            h.clone()
        } else {
            SeriesParams::for_tolerance(1e-6).consts()
        };
        if m.name == "profile_cos_power" {
            // Variant::header's const (pow, not binary powering)
            hdr.push_str("const COS_POWER_INT: bool = false;\n");
        }
        if m.name != "airlight" && m.name != "window" {
            // Variant::header's profile kinds, every kind compiled in
            // (render_entry's light_profile)
            hdr.push_str(&shader::profile_kind_consts(true, true, true));
            // and Variant::header's closed-form const (closed_form.wgsl)
            hdr.push_str(&shader::closed_consts(0));
        }
        if m.name == "segment_entry" {
            // frame_source's const, the shadow walk compiled in
            hdr.push_str("const SHADOWS: bool = true;\n");
        }
        let src = compose(&roots, &hdr).unwrap();
        if let Err(e) = shader::validate(&src) {
            panic!("module {}: {e}", m.name);
        }
    }
    eprintln!("validated {} modules", MODULES.len());
}

fn write_all_backends(name: &str, entry: &str, module: &naga::Module, info: &naga::valid::ModuleInfo) {
    use naga::back::{glsl, hlsl, msl, spv};
    spv::write_vec(module, info, &spv::Options::default(), None).unwrap_or_else(|e| panic!("{name}: SPIR-V: {e}"));
    msl::write_string(module, info, &msl::Options::default(), &msl::PipelineOptions::default())
        .unwrap_or_else(|e| panic!("{name}: MSL: {e}"));
    let mut s = String::new();
    hlsl::Writer::new(&mut s, &hlsl::Options::default(), &hlsl::PipelineOptions::default())
        .write(module, info, None)
        .unwrap_or_else(|e| panic!("{name}: HLSL: {e}"));
    let mut g = String::new();
    let opts = glsl::Options {
        version: glsl::Version::Desktop(430),
        ..Default::default()
    };
    let popts = glsl::PipelineOptions {
        shader_stage: naga::ShaderStage::Compute,
        entry_point: entry.to_string(),
        multiview: None,
    };
    glsl::Writer::new(
        &mut g,
        module,
        info,
        &opts,
        &popts,
        naga::proc::BoundsCheckPolicies::default(),
    )
    .and_then(|mut w| w.write())
    .unwrap_or_else(|e| panic!("{name}: GLSL: {e}"));
}

#[test]
fn every_variant_validates_and_translates() {
    let mut n = 0;
    for tol in [1e-3, 1e-4, 1e-6] {
        for v in Variant::all(SeriesParams::for_tolerance(tol)) {
            let src = v.source().unwrap();
            let (module, info) = shader::validate(&src).unwrap_or_else(|e| panic!("{v:?}: {e}"));
            assert!(module.entry_points.iter().any(|e| e.name == v.entry_point()), "{v:?}");
            write_all_backends(&format!("{v:?}"), v.entry_point(), &module, &info);
            n += 1;
        }
    }
    assert!(n > 0, "no variant found");
    eprintln!("validated and translated {n} variants");
}

/// The frame modules (render pass, air-light pass with the shadow walk) of
/// the scene variants the examples use, through the same back ends (the
/// SPIR-V writer is what wgpu runs on Vulkan).
#[test]
fn frame_sources_validate_and_translate() {
    for (phase, cos_power, cone, tabulated) in [
        (shader::PhaseKind::Isotropic, false, false, false),
        (shader::PhaseKind::Hg, true, true, false),
        (shader::PhaseKind::DoubleHg, true, false, true),
    ] {
        let v = Variant {
            entry: shader::Entry::Eval,
            phase,
            cos_power,
            cos_power_int: cos_power,
            cone,
            tabulated,
            series: SeriesParams::for_tolerance(1e-4),
        };
        // the scene and the lights as storage buffers, as one uniform page
        // and as four (render.rs's buffer_layout), the lights uniform alone
        let layouts = [
            shader::BufferLayout::STORAGE,
            shader::BufferLayout {
                scene_pages: 1,
                page: 1024,
                lights: 1024,
            },
            shader::BufferLayout {
                scene_pages: 4,
                page: 4096,
                lights: 4096,
            },
            shader::BufferLayout {
                scene_pages: 0,
                page: 0,
                lights: 256,
            },
        ];
        for shadows in [false, true] {
            for layout in layouts {
                let src = shader::frame_source_with(v, shadows, layout).unwrap();
                assert_eq!(src.contains("var<uniform> scene:"), layout.scene_pages > 0);
                assert_eq!(src.contains("var<uniform> seg_lights:"), layout.lights > 0);
                let (module, info) =
                    shader::validate(&src).unwrap_or_else(|e| panic!("frame {v:?} {shadows} {layout:?}: {e}"));
                for entry in ["render_main", "segment_main"] {
                    write_all_backends(
                        &format!("frame {v:?} shadows {shadows} {layout:?} {entry}"),
                        entry,
                        &module,
                        &info,
                    );
                }
            }
        }
    }
}

#[test]
fn f64_is_rejected() {
    let src = "fn f(x: f64) -> f64 { return x * 2.0lf; }";
    assert!(shader::validate(src).is_err());
}

/// A user's kernel after `api::library`: its own bindings and entry point,
/// calling the stable entry `airlight_segment`.
const USER: &str = r#"
@group(0) @binding(0) var<storage, read> user_rays: array<vec4f>;
@group(0) @binding(1) var<storage, read> user_lights: array<AirlightLight>;
@group(0) @binding(2) var<uniform> user_medium: AirlightMedium;
@group(0) @binding(3) var<storage, read_write> user_out: array<vec4f>;
@compute @workgroup_size(64)
fn user_main(@builtin(global_invocation_id) id: vec3u) {
    let r = user_rays[id.x];
    user_out[id.x] = vec4f(airlight_segment(r.xyz, 0.0, r.w, user_lights[0], user_medium), 1.0);
}
"#;

#[test]
fn the_library_composes_into_a_user_shader_for_every_variant() {
    use airlight_core::{Light, MediumRgb, Phase, Profile};
    let phases = [
        Phase::Isotropic,
        Phase::Rayleigh,
        Phase::HenyeyGreenstein { g: 0.5 },
        Phase::DoubleHg {
            g1: 0.7,
            g2: -0.3,
            weight: 0.8,
        },
        Phase::Schlick { k: 0.4 },
        // (beyond shader::SCHLICK_CLOSED_MAX_K: Schlick's series family)
        Phase::Schlick { k: 0.95 },
        Phase::CornetteShanks { g: 0.6 },
    ];
    let point = Light::point([0.0, 3.0, 2.0]).unwrap();
    let cos = Light::spot([0.0, 3.0, 2.0], [0.0, -1.0, 0.0], Profile::CosPower { exponent: 8.0 }).unwrap();
    let cone = Light::spot([0.0, 3.0, 2.0], [0.0, -1.0, 0.0], Profile::cone(10.0, 20.0).unwrap()).unwrap();
    let mut n = 0;
    for phase in phases {
        let m = MediumRgb::new([0.02, 0.03, 0.04], [0.05; 3], phase).unwrap();
        for lights in [vec![point], vec![point, cos], vec![cone], vec![cos, cone]] {
            for tol in [1e-3, 1e-6] {
                let lib = airlight_gpu::api::library(&m, &lights, tol).unwrap();
                // a library: no bindings, no entry points of its own
                let (module, _) = shader::validate(&lib).unwrap_or_else(|e| panic!("{phase:?}: {e}"));
                assert!(module.entry_points.is_empty() && module.global_variables.is_empty());
                let f = module
                    .functions
                    .iter()
                    .find(|(_, f)| f.name.as_deref() == Some("airlight_segment"))
                    .map(|(_, f)| f)
                    .expect("airlight_segment");
                assert_eq!(f.arguments.len(), 5);
                let ret = f.result.as_ref().expect("a result").ty;
                assert!(
                    matches!(
                        module.types[ret].inner,
                        naga::TypeInner::Vector {
                            size: naga::VectorSize::Tri,
                            scalar: naga::Scalar::F32
                        }
                    ),
                    "airlight_segment must return vec3f"
                );
                let src = format!("{lib}\n{USER}");
                let (module, info) = shader::validate(&src).unwrap_or_else(|e| panic!("{phase:?}: {e}"));
                write_all_backends(&format!("user shader {phase:?} tol {tol}"), "user_main", &module, &info);
                n += 1;
            }
        }
    }
    eprintln!("composed, validated and translated {n} user shaders");
    // the library's names are not the user's to redefine: naga says so
    let m = MediumRgb::new([0.02; 3], [0.05; 3], Phase::Isotropic).unwrap();
    let lib = airlight_gpu::api::library(&m, &[point], 1e-4).unwrap();
    let clash = format!("{lib}\n{USER}\nfn airlight_segment(x: f32) -> f32 {{ return x; }}");
    assert!(shader::validate(&clash).is_err());
    // the renderer's own air-light pass goes through the same entry's body:
    // airlight_segment_cx's cull and frame (airlight_segment_job), with the
    // cross product and foot of its camera rays formed from pixel offsets
    // (segment_entry.wgsl's camera_cx): the segment in one piece through
    // airlight_segment_cx, a shadowed one's lit pieces a window at a time
    // from one airlight_segment_job (window.wgsl), or, in the closed form's
    // variants, each through airlight_segment_cx (window_closed.wgsl)
    let v = Variant {
        entry: shader::Entry::Eval,
        phase: shader::PhaseKind::Hg,
        cos_power: true,
        cos_power_int: false,
        cone: true,
        tabulated: true,
        series: SeriesParams::for_tolerance(1e-4),
    };
    let frame = shader::frame_source(v, true).unwrap();
    let (module, _) = shader::validate(&frame).unwrap();
    assert!(module
        .functions
        .iter()
        .any(|(_, f)| f.name.as_deref() == Some("airlight_segment")));
    assert!(frame.contains("let sj = airlight_segment_job(d, first.y, pl.z, light, medium, cx);"));
    assert!(frame.contains("let tp = tail_plan_from(j, v_from);"));
    assert!(!frame.contains("sum = sum + airlight_segment_cx(d, pc.y, pc.z, light, medium, cx);"));
    let iso = Variant {
        phase: shader::PhaseKind::Isotropic,
        cos_power: false,
        cone: false,
        tabulated: false,
        ..v
    };
    assert!(iso.closed_form());
    let closed = shader::frame_source(iso, true).unwrap();
    shader::validate(&closed).unwrap();
    assert!(closed.contains("sum = sum + airlight_segment_cx(d, pc.y, pc.z, light, medium, cx);"));
    assert!(!closed.contains("tail_plan_from"));
    assert!(frame.contains("sum = sum + airlight_segment_cx(d, 0.0, t_max, light, medium, cx);"));
    assert!(frame.contains("let sj = airlight_segment_job(dir, t_min, t_max, light, medium, cx);"));
    assert!(frame.contains(
        "return max(airlight_body(j, ch, tp, tail_value(tp.n, tp.top, tp.nu_lo, tp.reg, j, ch)), vec3f(0.0));"
    ));
    assert!(frame.contains("let cx = camera_cx(k, d, b);"));
    assert!(lib
        .contains("return airlight_segment_cx(dir, t_min, t_max, light, medium, frame_cx(light.to_light.xyz, dir));"));
    // and a tabulated profile is refused with the light named
    let table = Profile::tabulated(&[0.0, 30.0, 60.0, 90.0], &[1.0, 0.8, 0.2, 0.0], 1.0).unwrap();
    let ies = Light::spot([0.0, 3.0, 0.0], [0.0, -1.0, 0.0], table).unwrap();
    let e = airlight_gpu::api::library(&m, &[point, ies], 1e-4).unwrap_err();
    assert!(e.to_string().contains("light 1"), "{e}");
}
