# The comparison suite: what `stiction compare --suite` runs, in this order.
# Not a scenario itself; each entry names a scenario file in this directory.
#   scenario:  the file (relative to this one)
#   transport: inproc (default) | dds-lockstep | dds-realtime
#   note:      one line shown in suite.md next to the scenario (optional)
#   drop_data_percent: dds transports: the UDP test transport drops this % of DATA
#   recorder:  dds transports: true (default) | false — start the recorder, a
#              check of the wire (the report comes from the nodes' own records)
#   sweep:     optional, in process only; runs the scenario once per (period, amplitude) of its
#              sine trajectory, named <name>-T<period>s-A<amplitude>. Each period
#              gives its own duration (steady-state window: one period on).
#   tune:      optional, in process and without sweep: lanes to tune first with
#              `stiction tune`'s search (its defaults: peak error, peak torque
#              <= 1.5x pd's, gain margin >= 2; on noise seed + 1), each then run
#              next to its shipped lane as tuned-<lane> (its file is written to
#              the run's directory). A lane left out is not tuned.
# All files are loaded and validated before anything runs. A model lane whose
# fitted friction file does not exist yet (in the fit directory: --fit-dir,
# else $STICTION_FIT_DIR, else out/identification; made by scripts/identify.sh
# or `stiction excite` + `stiction fit`) is left out of that scenario, with a
# message and a line in suite.md; every other missing file is an error.
suite:
  - scenario: paper.yaml
  - scenario: drift.yaml
  - scenario: load.yaml
  - scenario: encoder.yaml
  - scenario: encoder_filtered.yaml
  - scenario: speed_sweep.yaml
    sweep:
      amplitudes_rad: [0.005, 0.05, 0.5]
      periods:
        - {period_s: 2.0, duration_s: 12.0}
        - {period_s: 6.0, duration_s: 30.0}
        - {period_s: 20.0, duration_s: 60.0}
  - scenario: mismatch_asymmetric.yaml
    tune: [pd, model, srwnn]
    note: "asymmetric friction (config/joints/asymmetric.yaml); the model lane is fitted on this joint (scripts/identify.sh ... mismatch), tuned-* lanes tuned here by stiction tune"
  - scenario: mismatch_ripple.yaml
    tune: [pd, model, srwnn]
    note: "gear-mesh friction ripple (config/joints/ripple.yaml, encoder noise 3e-6 rad); model fitted on this joint, tuned-* lanes tuned here"
  - scenario: mismatch_gms.yaml
    tune: [pd, model, srwnn]
    note: "Generalized Maxwell-Slip friction (config/joints/gms.yaml); model fitted on this joint with M given, tuned-* lanes tuned here"
  - scenario: mismatch_thermal.yaml
    tune: [pd, model, srwnn]
    note: "friction that falls as the joint warms (config/joints/thermal.yaml); model fitted on this joint, tuned-* lanes tuned here"
  - scenario: transport.yaml
    transport: dds-realtime
    drop_data_percent: 1
    recorder: false
    note: "dds-realtime on UDP with 1 % of DATA messages dropped (Fast DDS test transport); no jitter injected (see transport.yaml)"
  - scenario: arm.yaml
    note: "a 6-joint cobot arm (Franka Emika Panda friction, Gaz et al. 2019), pd, model and srwnn per joint, in process; the model lanes are fitted per joint (scripts/identify.sh ... arm; left out without those fits)"
  - scenario: cell16.yaml
    transport: dds-realtime
    recorder: false
    note: "16 joints (two arms and a base), one srwnn lane each, in one joint process and one controller process over dds-realtime"
