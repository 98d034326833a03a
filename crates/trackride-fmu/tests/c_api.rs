//! The FMI 3.0 C functions called in-process as an importer calls them:
//! instantiate from a resources folder, set inputs, step, get outputs,
//! free. A run over the sine course reproduces `simulate`; bad calls give
//! `fmi3Error` with a logged message and no panic; the declared direct
//! dependencies are the inputs that move each output.

use std::ffi::{CStr, CString, c_char, c_void};
use std::path::PathBuf;
use std::ptr::{null, null_mut};

use trackride::sim::{self, RoadInput, Solver};
use trackride::terrain::Course;
use trackride::vehicle::{BMP2_FILE_NAME, BMP2_TOML};
use trackride::{Model, Vehicle, units};
use trackride_fmu::api::*;
use trackride_fmu::layout::Role;
use trackride_fmu::{ExportedModel, FmuConfig, SolverName};

/// Messages the FMU logged, collected through `instanceEnvironment`.
#[derive(Default)]
struct Log {
    lines: Vec<(Fmi3Status, String, String)>,
}

unsafe extern "C" fn collect(
    env: *mut c_void,
    status: Fmi3Status,
    category: *const c_char,
    message: *const c_char,
) {
    let log = unsafe { &mut *env.cast::<Log>() };
    let text = |p| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    log.lines.push((status, text(category), text(message)));
}

/// A resources folder for the BMP-II with `config`, and its model.
fn resources(tag: &str, config: &FmuConfig) -> (PathBuf, ExportedModel) {
    let dir =
        std::env::temp_dir().join(format!("trackride-fmu-c-api-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let model = ExportedModel::load(BMP2_TOML, BMP2_FILE_NAME, &config.to_toml()).unwrap();
    for (path, bytes) in model.archive_files() {
        if let Some(name) = path.strip_prefix("resources/") {
            std::fs::write(dir.join(name), bytes).unwrap();
        }
    }
    (dir, model)
}

fn linear_config() -> FmuConfig {
    let v = Vehicle::bmp2();
    FmuConfig::new(
        SolverName::Linear,
        15.0,
        trackride::sim::stepper::default_channels(&v),
    )
}

/// Instantiate from `dir` with `token`, logging into `log`.
fn instantiate(dir: &std::path::Path, token: &str, log: &mut Log) -> *mut c_void {
    let name = CString::new("bmp2").unwrap();
    let token = CString::new(token).unwrap();
    let path = CString::new(format!("{}/", dir.display())).unwrap();
    unsafe {
        fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            path.as_ptr(),
            false,
            false,
            false,
            false,
            null(),
            0,
            (log as *mut Log).cast(),
            Some(collect),
            null(),
        )
    }
}

fn vr(model: &ExportedModel, name: &str) -> u32 {
    model.layout.value_reference(name).unwrap()
}

fn set(inst: *mut c_void, vrs: &[u32], values: &[f64]) -> Fmi3Status {
    unsafe { fmi3SetFloat64(inst, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
}

fn get(inst: *mut c_void, vrs: &[u32]) -> Vec<f64> {
    let mut out = vec![f64::NAN; vrs.len()];
    let s = unsafe { fmi3GetFloat64(inst, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
    assert_eq!(s, Fmi3Status::Ok);
    out
}

fn step(inst: *mut c_void, t: f64, h: f64) -> Fmi3Status {
    let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
    let s = unsafe {
        fmi3DoStep(
            inst,
            t,
            h,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        )
    };
    if s == Fmi3Status::Ok {
        assert!(!event && !terminate && !early);
        assert!((last - (t + h)).abs() < 1e-12 * (1.0 + t));
    }
    s
}

fn initialize(inst: *mut c_void) {
    unsafe {
        assert_eq!(
            fmi3EnterInitializationMode(inst, false, 0.0, 0.0, false, 0.0),
            Fmi3Status::Ok
        );
        assert_eq!(fmi3ExitInitializationMode(inst), Fmi3Status::Ok);
    }
}

#[test]
fn an_output_named_as_an_input_is_refused() {
    let mut config = linear_config();
    config.outputs.push("road_L1".into());
    let e = ExportedModel::load(BMP2_TOML, BMP2_FILE_NAME, &config.to_toml()).unwrap_err();
    assert!(
        matches!(e, trackride_fmu::FmuError::NameClash { ref name } if name == "road_L1"),
        "{e}"
    );
}

#[test]
fn the_version_is_3_0() {
    assert_eq!(
        unsafe { CStr::from_ptr(fmi3GetVersion()) }
            .to_str()
            .unwrap(),
        "3.0"
    );
}

#[test]
fn a_run_over_the_sine_course_through_the_c_api_reproduces_simulate() {
    let config = linear_config();
    let (dir, model) = resources("sine", &config);
    let mut log = Log::default();
    let inst = instantiate(&dir, &model.token, &mut log);
    assert!(!inst.is_null(), "{:?}", log.lines);
    initialize(inst);

    let v = Vehicle::bmp2();
    let course = Course::builtin("sine-7m").unwrap();
    let speed = units::kmh_to_mps(15.0);
    let (duration, dt): (f64, f64) = (8.0, 1e-3);
    let road = RoadInput::new(&v, &course, speed);
    let m = v.stations.len();
    let road_vr: Vec<u32> = v
        .stations
        .iter()
        .map(|s| vr(&model, &format!("road_{}", s.name)))
        .collect();
    let vel_vr: Vec<u32> = v
        .stations
        .iter()
        .map(|s| vr(&model, &format!("road_vel_{}", s.name)))
        .collect();
    let out_vr: Vec<u32> = config.outputs.iter().map(|n| vr(&model, n)).collect();
    let (mut r0, mut r1, mut scratch) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    let n_steps = (duration / dt).round() as usize;
    let mut rows = Vec::with_capacity(n_steps + 1);
    road.eval(0.0, &mut r0, &mut scratch);
    for k in 0..=n_steps {
        // The road at the step start and the rate to the next sample: the
        // first-order hold `simulate` steps with.
        road.eval((k + 1) as f64 * dt, &mut r1, &mut scratch);
        let rate: Vec<f64> = r0.iter().zip(&r1).map(|(a, b)| (b - a) / dt).collect();
        assert_eq!(set(inst, &road_vr, &r0), Fmi3Status::Ok);
        assert_eq!(set(inst, &vel_vr, &rate), Fmi3Status::Ok);
        rows.push(get(inst, &out_vr));
        if k < n_steps {
            assert_eq!(step(inst, k as f64 * dt, dt), Fmi3Status::Ok);
        }
        std::mem::swap(&mut r0, &mut r1);
    }
    let t_vr = vr(&model, "time");
    assert!((get(inst, &[t_vr])[0] - duration).abs() < 1e-9);
    unsafe {
        assert_eq!(fmi3Terminate(inst), Fmi3Status::Ok);
        fmi3FreeInstance(inst);
    }
    assert!(
        log.lines.iter().all(|l| l.0 == Fmi3Status::Ok),
        "{:?}",
        log.lines
    );

    let model_v = Model::from_vehicle(&v);
    let names: Vec<&str> = config.outputs.iter().map(String::as_str).collect();
    let simulator = sim::Simulator::new(&v, &model_v, dt, Solver::Linear, Some(&names)).unwrap();
    let want = simulator.run(&road, speed, duration, &mut |_| {}).unwrap();
    for (c, name) in names.iter().enumerate() {
        let w = &want.channel(name).unwrap().data;
        let range = w.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - w.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(range > 0.0, "{name} moves");
        for (k, (row, &wk)) in rows.iter().zip(w).enumerate() {
            assert!(
                (row[c] - wk).abs() <= 1e-9 * range,
                "{name} at sample {k}: {} vs {wk}",
                row[c]
            );
        }
    }
}

#[test]
fn bad_calls_are_refused_with_fmi3_error_and_a_message() {
    let config = linear_config();
    let (dir, model) = resources("bad", &config);
    let mut log = Log::default();

    // A token of another export, no resources, a null name: no instance.
    assert!(instantiate(&dir, "0123-4567", &mut log).is_null());
    assert!(
        log.lines.last().unwrap().2.contains("does not match"),
        "{:?}",
        log.lines
    );
    assert!(instantiate(&dir.join("nowhere"), &model.token, &mut log).is_null());
    assert!(
        log.lines.last().unwrap().2.contains("cannot read"),
        "{:?}",
        log.lines
    );
    let token = CString::new(model.token.clone()).unwrap();
    let no_name = unsafe {
        fmi3InstantiateCoSimulation(
            null(),
            token.as_ptr(),
            null(),
            false,
            false,
            false,
            false,
            null(),
            0,
            (&mut log as *mut Log).cast(),
            Some(collect),
            null(),
        )
    };
    assert!(no_name.is_null());
    assert!(
        unsafe {
            fmi3InstantiateModelExchange(null(), null(), null(), false, false, null_mut(), None)
        }
        .is_null()
    );

    // Null instances.
    unsafe {
        assert_eq!(
            fmi3DoStep(
                null_mut(),
                0.0,
                1e-3,
                true,
                null_mut(),
                null_mut(),
                null_mut(),
                null_mut()
            ),
            Fmi3Status::Error
        );
        assert_eq!(fmi3Reset(null_mut()), Fmi3Status::Error);
        fmi3FreeInstance(null_mut());
    }

    let inst = instantiate(&dir, &model.token, &mut log);
    assert!(!inst.is_null());
    let before = log.lines.len();
    let out = vr(&model, "accel_seat");
    let road = vr(&model, "road_L1");
    let speed = vr(&model, "speed_kmh");
    // Stepping before initialisation.
    assert_eq!(step(inst, 0.0, 1e-3), Fmi3Status::Error);
    // An output, an unknown reference, a non-finite value, mismatched lengths.
    assert_eq!(set(inst, &[out], &[1.0]), Fmi3Status::Error);
    assert_eq!(set(inst, &[100_000], &[1.0]), Fmi3Status::Error);
    assert_eq!(set(inst, &[road], &[f64::NAN]), Fmi3Status::Error);
    assert_eq!(set(inst, &[road, road], &[1.0]), Fmi3Status::Error);
    assert_eq!(
        unsafe { fmi3SetFloat64(inst, [road].as_ptr(), 1, null(), 1) },
        Fmi3Status::Error
    );
    // Types the FMU has none of; the constant strings.
    let mut i32s = [0i32];
    assert_eq!(
        unsafe { fmi3GetInt32(inst, [road].as_ptr(), 1, i32s.as_mut_ptr(), 1) },
        Fmi3Status::Error
    );
    let name_vr = vr(&model, "vehicle_name");
    let text = CString::new("other").unwrap();
    assert_eq!(
        unsafe { fmi3SetString(inst, [name_vr].as_ptr(), 1, [text.as_ptr()].as_ptr(), 1) },
        Fmi3Status::Error
    );
    let mut value = [0.0];
    assert_eq!(
        unsafe { fmi3GetFloat64(inst, [name_vr].as_ptr(), 1, value.as_mut_ptr(), 1) },
        Fmi3Status::Error
    );
    let mut strings: [*const c_char; 2] = [null(); 2];
    let hash_vr = vr(&model, "vehicle_hash");
    assert_eq!(
        unsafe {
            fmi3GetString(
                inst,
                [name_vr, hash_vr].as_ptr(),
                2,
                strings.as_mut_ptr(),
                2,
            )
        },
        Fmi3Status::Ok
    );
    assert_eq!(
        unsafe { CStr::from_ptr(strings[0]) }.to_str().unwrap(),
        model.vehicle.name
    );
    assert_eq!(
        unsafe { CStr::from_ptr(strings[1]) }.to_str().unwrap(),
        model.vehicle_hash
    );
    // The speed parameter: settable until Step Mode.
    assert_eq!(set(inst, &[speed], &[20.0]), Fmi3Status::Ok);
    initialize(inst);
    assert_eq!(get(inst, &[speed]), [20.0]);
    assert_eq!(set(inst, &[speed], &[25.0]), Fmi3Status::Error);
    // A step from the wrong time, a second initialisation.
    assert_eq!(step(inst, 1.0, 1e-3), Fmi3Status::Error);
    assert_eq!(
        unsafe { fmi3EnterInitializationMode(inst, false, 0.0, 0.0, false, 0.0) },
        Fmi3Status::Error
    );
    // Not provided.
    assert_eq!(unsafe { fmi3EnterEventMode(inst) }, Fmi3Status::Error);
    assert_eq!(unsafe { fmi3SetTime(inst, 1.0) }, Fmi3Status::Error);
    let mut size = 0usize;
    assert_eq!(
        unsafe { fmi3SerializedFMUStateSize(inst, null_mut(), &mut size) },
        Fmi3Status::Error
    );
    // Each refusal said why.
    let errors: Vec<_> = log.lines[before..]
        .iter()
        .filter(|l| l.0 == Fmi3Status::Error)
        .collect();
    assert_eq!(errors.len(), 15, "{errors:?}");
    assert!(
        errors
            .iter()
            .all(|l| l.1 == "logStatusError" && l.2.starts_with("bmp2: ")),
        "{errors:?}"
    );
    assert!(
        errors
            .iter()
            .any(|l| l.2.contains("not allowed in Instantiated")),
        "{errors:?}"
    );

    // A failed step (of no length, of 1e9 s) fails the instance; reset
    // brings it back.
    assert_eq!(step(inst, 0.0, 0.0), Fmi3Status::Error);
    assert_eq!(step(inst, 0.0, 1e-3), Fmi3Status::Error);
    assert!(
        log.lines
            .last()
            .unwrap()
            .2
            .contains("not allowed in the failed state")
    );
    unsafe { assert_eq!(fmi3Reset(inst), Fmi3Status::Ok) };
    initialize(inst);
    assert_eq!(step(inst, 0.0, 1e9), Fmi3Status::Error);
    unsafe {
        assert_eq!(fmi3Reset(inst), Fmi3Status::Ok);
        assert_eq!(get(inst, &[speed]), [15.0]);
        initialize(inst);
    }
    assert_eq!(step(inst, 0.0, 1e-3), Fmi3Status::Ok);
    unsafe { fmi3FreeInstance(inst) };
}

#[test]
fn a_saved_state_restored_repeats_the_same_steps() {
    let config = linear_config();
    let (dir, model) = resources("state", &config);
    let mut log = Log::default();
    let inst = instantiate(&dir, &model.token, &mut log);
    initialize(inst);
    let force = vr(&model, "force_L2");
    let out: Vec<u32> = config.outputs.iter().map(|n| vr(&model, n)).collect();
    assert_eq!(set(inst, &[force], &[2_000.0]), Fmi3Status::Ok);
    for k in 0..100 {
        assert_eq!(step(inst, k as f64 * 1e-3, 1e-3), Fmi3Status::Ok);
    }
    let mut state: *mut c_void = null_mut();
    assert_eq!(unsafe { fmi3GetFMUState(inst, &mut state) }, Fmi3Status::Ok);
    let run = |inst| {
        for k in 100..200 {
            assert_eq!(step(inst, k as f64 * 1e-3, 1e-3), Fmi3Status::Ok);
        }
        get(inst, &out)
    };
    let first = run(inst);
    assert_eq!(unsafe { fmi3SetFMUState(inst, state) }, Fmi3Status::Ok);
    assert_eq!(set(inst, &[force], &[2_000.0]), Fmi3Status::Ok);
    let second = run(inst);
    assert_eq!(first, second);
    unsafe {
        assert_eq!(fmi3FreeFMUState(inst, &mut state), Fmi3Status::Ok);
        assert!(state.is_null());
        fmi3FreeInstance(inst);
    }
}

#[test]
fn the_declared_dependencies_are_the_inputs_that_move_each_output() {
    // Every channel of the linear model but the road heights (the inputs
    // themselves): perturb one input at a time from rest and see which
    // outputs change at once (no step between).
    let v = Vehicle::bmp2();
    let all: Vec<String> = sim::available_channels(&v)
        .into_iter()
        .filter(|(name, _, kind)| *kind != sim::ChannelKind::State && !name.starts_with("road_"))
        .map(|(name, _, _)| name)
        .collect();
    let config = FmuConfig::new(SolverName::Linear, 15.0, all);
    let (dir, model) = resources("deps", &config);
    let mut log = Log::default();
    let inst = instantiate(&dir, &model.token, &mut log);
    initialize(inst);
    let outputs: Vec<(u32, usize)> = model
        .layout
        .variables
        .iter()
        .enumerate()
        .filter_map(|(vr, v)| match v.role {
            Role::Output(i) => Some((vr as u32, i)),
            _ => None,
        })
        .collect();
    let out_vr: Vec<u32> = outputs.iter().map(|o| o.0).collect();
    let base = get(inst, &out_vr);
    let inputs: Vec<u32> = model
        .layout
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            matches!(
                v.role,
                Role::Road(_) | Role::RoadVelocity(_) | Role::Force(_)
            )
        })
        .map(|(vr, _)| vr as u32)
        .collect();
    let mut moved = vec![Vec::new(); outputs.len()];
    for &input in &inputs {
        assert_eq!(set(inst, &[input], &[1.0]), Fmi3Status::Ok);
        let now = get(inst, &out_vr);
        for (o, (a, b)) in now.iter().zip(&base).enumerate() {
            if a != b {
                moved[o].push(input);
            }
        }
        assert_eq!(set(inst, &[input], &[0.0]), Fmi3Status::Ok);
    }
    for (o, &(out, i)) in outputs.iter().enumerate() {
        assert_eq!(
            moved[o], model.layout.dependencies[i],
            "{}",
            model.layout.variables[out as usize].name
        );
        let mut n = 0usize;
        assert_eq!(
            unsafe { fmi3GetNumberOfVariableDependencies(inst, out, &mut n) },
            Fmi3Status::Ok
        );
        assert_eq!(n, moved[o].len());
    }
    // Some outputs do depend on inputs directly, some not at all.
    assert!(moved.iter().any(|m| m.is_empty()) && moved.iter().any(|m| !m.is_empty()));
    unsafe { fmi3FreeInstance(inst) };
}
