# PD plus Coulomb feedforward, the friction compensation that robot drivers
# ship (i2rt's; UR's FrictionModelController has it with a viscous term):
#   τ = kv·r + F̂c·tanh(θ̇d/ε),  r = ė + Λe
# The pd lane's feedback, plus a Coulomb torque in the direction of the
# desired velocity θ̇d (position-only feedback: no measured velocity exists).
# tanh rather than sgn, so that the feedforward does not chatter where θ̇d
# crosses zero. It knows nothing of break-away (Fs > Fc), of the Stribeck dip
# or of presliding: that is the part the fitted LuGre lane and the SRWNN add.
#
# F̂c is what a user reads off the static friction map: `stiction fit --model
# coulomb-viscous` on the velocity sweep, or the drive's datasheet. 0.85 N·m is
# the nominal joint's Fc (config/joints/nominal.yaml).
#
# ε measured on config/scenarios/paper.yaml (θ̇d peaks at 0.052 rad/s; build/bin/
# stiction compare, peak error against pd's 4.851e-3 rad): ε = 0.0005 rad/s 4.0×,
# 0.002 rad/s 4.1×, 0.01 rad/s 2.9× (the feedforward arrives too late after
# each reversal). Peak torque 1.05 N·m, as pd's.
type: pd-coulomb
feedback:
  lambda_per_s: 5.0          # Λ, as the pd lane
  kv_nm_s_rad: 40.0          # kv, as the pd lane
  error_rate_filter_hz: 0.0
coulomb_nm: 0.85             # F̂c [N·m]
velocity_smoothing_rad_s: 0.002  # ε [rad/s]
