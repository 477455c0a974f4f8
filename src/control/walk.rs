//! The runner: `sagittal11` in a planar Rapier world on a half-space at 1 kHz,
//! driven by the controllers of this module.
//!
//! Each step: pad forces and joint springs at the current pose
//! (`contact_pass`, `spring_pass`), then the controller reads the state
//! (`q`, `v` from the named joints) and the pad telemetry, solves
//! [`feedback::solve`] and applies the six torques (saturated at the URDF
//! effort limits), then the Rapier step (`advance`). This is the order of the
//! plugin's `Sense → Control → Contact → Step` with the contact forces of the
//! current pose available to the controller.
//!
//! # Scenarios and status (measured at 1 kHz, `Gains::sampled`, anchor stiction)
//! - [`Scenario::Stand`]: quiet standing in double stance, both feet flat
//!   (pinned at both pads), equal planned shares. **Works**: 10 s standing,
//!   HAT COM within 0.97 mm of its start (in the first 50 ms; RMS 0.08 mm),
//!   torso within 0.0005 rad, pads carry 784.8 N of 784.8 N, peak torques
//!   ≈ 34 N m (ankle, at the start), no saturation, no torque drift
//!   (`tests/control_stand.rs`, `examples/control_measure.rs`). On Eq. 3.2's
//!   regularised friction (`stiction: None`) the feet creep and the knee and
//!   ankle torques drift (≈ 4 N m/s).
//! - [`Scenario::OneLeg`]: from standing, the leg's ground-force share is
//!   ramped to zero (minimum jerk, `Sharing::GroundForce`), the leg lifts off
//!   when its measured load is under 10 N and follows a swing planned from its
//!   measured state; the other foot holds the torso in single stance.
//!   **Works**: 9 s on one foot, COM error at most 0.97 mm (the start
//!   settling; after lift-off under 0.1 mm), RMS 0.10 mm, torso within
//!   0.0005 rad, peak stance ankle torque 64 N m, no saturation. The released
//!   foot rolls on its forefoot pin as its heel unloads and carries 0 N at
//!   lift-off (the end of the ramp), so the hip torques stay continuous and the
//!   stance foot stays flat.
//! - [`Scenario::Step`]: one step and stop. **Works at the tested
//!   parameters** (`tests/control_step.rs`: 0.15 m step, knee −0.6 stance,
//!   0.6 s swing, 0.8 s shift): lift-off at 1.0 s, heel strike at ≈ 1.57 s,
//!   load transfer, both feet flat from ≈ 2.3 s (on the anchors the load
//!   swaps slowly between them, 320–470 N each, while the COM stays put; on
//!   Eq. 3.2's friction it settles at 392 N each), the HAT COM within 2.8 mm
//!   of its moving reference (RMS 0.8 mm), torso within
//!   0.002 rad, no saturation, on both friction models. Two things made it
//!   work: after touchdown the feet share the ground moments about their
//!   centres ([`feedback::Sharing::GroundWrench`]) instead of the hip torques
//!   (Eq. 5.67 put the trailing foot's COP on its toe while the leading foot
//!   had room), and a foot that is not flat in double stance is a
//!   [`feedback::LegTask::Rolling`] foot (pinned, its rotation driven flat by
//!   PD) rather than free about its pin (a free one-pin foot tipped toe-up
//!   about the heel or rolled over the toe; with it free at landing, torque
//!   spikes of 10⁴–10⁶ N m were measured). **Fragile**: of 18 neighbouring
//!   runs (step 0.10/0.20 m, shift 1.0/1.2 s, knee −0.45/−0.5/−0.7, swing
//!   0.5/0.7 s, each on both friction models) 4 fall, late (2.9–3.6 s), and
//!   the 0.20 m step saturates by 334 N m. The one examined (knee −0.45,
//!   anchor stiction) fell with both feet off flat at once: only one foot row
//!   fits in the control model, so the other turned freely, and both feet
//!   stood on their heels, toes up, the trailing foot slipping 11 cm forward
//!   on its anchor before the fall. The shift's deceleration
//!   needs the COP ≈ a h / g ≈ 7 cm ahead of the COM at 0.8 s, near both
//!   toes; shorter shifts need it outside the feet. With the straighter
//!   stance (knee −0.3) the landing leg is near full extension and the
//!   double-stance model is near-singular at heel strike.
//! - With Table A.2's Hunt–Crossley points at the pad spheres
//!   (`WalkOptions::pads`, `gaitlab walk --contact hunt-crossley`) the model
//!   stands (each point sinks 22.8–23.7 mm, Eq. 3.1 at rest gives 22.8 mm,
//!   against 4.6–7.2 mm on the volumetric pads), but the step never lands:
//!   the swing ends with the heel 3 mm into the ground, where the soft point
//!   carries about 2 N, below the touchdown threshold, and the model stays
//!   on one leg to the end (3.0 s of single stance, points sunk up to 37 mm).
//! - [`Scenario::Walk`], walking on the SLIP ([`super::gait`]). **Walks at 0.6–0.8 m/s on
//!   the volumetric pads (1.0 m/s on a softer SLIP), starts from standing and stops
//!   standing; walks at 1.2 m/s within 1 cm of the SLIP when brought up to speed from
//!   standing ([`WalkOptions::fast_from_standing`], `gaitlab walk --gait fast`), 2.6 cm
//!   from it when begun in motion.** The walk
//!   starts in motion at mid single stance (the limit cycle's section): the stance foot flat
//!   on its foot point, the HAT COM at the SLIP mass with its velocity, the other leg
//!   mid-swing on its path, all joint rates set (`World::set_robot_joint_rates`). The torso
//!   tracks the SLIP's COM, velocity and acceleration; the double-stance shares are the SLIP
//!   legs' vertical forces (zero at the SLIP's touchdown and lift-off, so the hand-over is
//!   continuous); the trailing leg is released when the SLIP lifts it and swings along a
//!   world-space ankle path ([`swing::FootSwing`]) to the SLIP's next foot point, landing
//!   flat at the SLIP's touchdown time. [`WalkOptions::walk`] uses [`Gains::walking`]: a
//!   stiffer vertical COM loop (20 rad/s, ζ = 1) and **contact-mode damping**
//!   ([`feedback::contact_mode_damping`], 5/10/5 N m s/rad at hip/knee/ankle on the part of
//!   the measured velocity the stance constraints project away). The landing and trailing
//!   feet bounce on their forefoot pads at about 30 Hz (loads swinging 0–1750 N within
//!   60 ms, the landing foot off the ground for 60 ms) and the pinned feet of the control
//!   model neither see nor damp it; the pads' own damping (Table B.1) is under 2 % of their
//!   elastic force. Measured (`gaitlab walk --steps 20 --json --grf-csv F`,
//!   `tests/control_gait.rs`) at the default [`GaitSpec`] (0.6 m/s, 35 kN/m, 0.3 rad, rest
//!   length 1.25 m, foot point 95 mm ahead of the ankle: a 0.37 m step of 0.62 s):
//!   - 20 steps, each through a double stance, and on past 200 steps without a fall
//!     (before the contact-mode damping it fell after 29); HAT COM within 2.8 mm of the SLIP
//!     (RMS 0.8 mm); torso within 0.0066 rad; pads compressed at most 14.2 mm (heel) and
//!     7.2 mm (forefoot), under their 22.8 and 13.2 mm thickness (14.4 and 8.0 mm over 200
//!     steps); the mean vertical GRF over 17 whole steps equals body weight within 1 %. At
//!     0.5 and 0.25 ms steps this gait falls after 3 steps, its trailing ankle held at its
//!     −0.87 rad plantarflexion limit through a double stance that does not end (with
//!     `ky = 100` it walked at both); over the 77 gaits around 0.8 m/s below, every one
//!     walks at 0.5 and at 0.25 ms (`ky = 100`: 55 and 52). Landing the swing foot
//!     forefoot first, 0.01–0.05 rad toe-down ([`GaitSpec::landing_toe_down`],
//!     `--landing-toe-down`), it walks 20 steps at 1, 0.5 and 0.25 ms (0.03 rad: within
//!     3.1 mm at each, `tests/control_gait.rs`). Flat stays the default: with 0.03 rad, 76
//!     of the 81 gaits around 0.8 m/s walk (74 flat) and 23 of 72 from 0.6 to 1.2 m/s (23
//!     flat), but none of the 36 at 1.2 m/s below (12 flat).
//!   - Torques (`joint_torques` of the summary, [`super::torques`]: the commands of both
//!     legs over every control step of the 20 steps): medians 26 (hip), 51 (knee), 29
//!     (ankle) N m, 95th percentiles 117, 163, 106 N m (1.46, 2.04, 1.32 N m/kg; human
//!     walking peaks near 1, 1 and 1.5 N m/kg); 1.1 % of the hip commands exceed the
//!     240 N m limit (up to 820 N m, saturated by the world; 4.4 % and 1212 N m without
//!     the damping), 0.5 % of the knee and of the ankle commands (a knee or an ankle in 0.9
//!     and 1.0 % of the control steps), mostly at phase changes. On Rapier's rigid contact
//!     the 95th percentiles are 135, 145 and 104 N m; a walk that starts from standing and
//!     stops after 6 steps, 88, 119 and 92 N m.
//!     By phase (`joint_torques_by_phase`, N m/kg at the 95th percentile, hip/knee/ankle):
//!     single stance 0.90/1.51/1.39, swing 0.69/0.23/0.03, the leading leg of a double
//!     stance 1.89/0.88/1.32, the trailing leg 1.96/2.85/0.89. The stance knee is flexed
//!     0.75–0.83 rad (humans: 0.1–0.35): a SLIP rest length of 1.25 m holds the HAT COM
//!     6–9 cm below where straight legs put it (1.31 m). Longer SLIP legs lower the
//!     single-stance knee (1.41, 1.16 N m/kg at 1.27, 1.29 m) and raise the double
//!     stance's hips (2.35, 3.24 trailing).
//!   - **Double-stance forces** ([`WalkOptions::double_stance_forces`],
//!     `--double-stance-forces`). Parallel foot forces ([`Sharing::GroundWrench`], the
//!     default) put the trailing foot's force behind its hip, the leading one's ahead of
//!     it, and the two hips hold opposite torques (in a 1.2 m/s double stance about
//!     +290 and −260 N m at once). Leaning each foot's force like its SLIP leg, toward
//!     the mass ([`DoubleStanceForces::SlipLegs`], [`Sharing::SlipLegs`]), passes it near
//!     the hip. At the default gait it brings the hip's 95th percentile to 0.91 N m/kg
//!     (human peak about 1.0) from 1.46, the knee's to 1.73 from 2.04; in double stance
//!     the hips to 1.51/1.61 (leading, trailing) from 1.89/1.96 and the trailing knee to
//!     2.42 from 2.85; COM within 2.7 mm (`tests/control_gait.rs`). Over 27 gaits around
//!     0.8 m/s (0.7/0.8/0.9 m/s × 30/35/40 kN/m × 0.3/0.35/0.4 rad), 16 walk 20 steps
//!     with either and 15 within 1 cm with both: on those, the hip's 95th percentile is
//!     lower in 14 (median 1.41 from 2.11 N m/kg), the knee's in 14 (2.39 from 2.58), and
//!     the COM error median 5.0 from 5.9 mm. Of 72 gaits at 0.6 m/s (rest length 1.25–1.28
//!     m × 30/35/40 kN/m × 0.28/0.3/0.32 rad × foot point 95/110 mm) 30 walk within 1 cm
//!     with it (28 parallel); the one with the lowest largest ratio to the human peaks,
//!     1.28 m, 30 kN/m, 0.3 rad, 95 mm, has 95th percentiles 0.95/1.56/1.30 N m/kg within
//!     2.9 mm (parallel's: 1.28 m, 35 kN/m, 0.28 rad, 1.38/1.80/1.32): the knee stays
//!     above the human 1.0, carried in the trailing leg's double stance and the crouched
//!     single stance. At 1.0 m/s (25 kN/m, 0.4 rad, 90 mm): hip
//!     1.50 from 2.23, COM within 5.1 from 5.9 mm. Stops (0.8 m/s from standing, 2–6 change
//!     steps, stop after 6/10/14): 11 of 15 stop without falling (12 parallel), 8 of them
//!     standing still (8). It is not the default because no 1.2 m/s gait begun in motion
//!     walks with it (from standing one does, "1.2 m/s within 1 cm" below):
//!     the headline gait falls after 2 steps, and of 27 settings around it (1.25–1.27
//!     m × 18–22 kN/m × 0.48–0.52 rad, 110 mm) none walks 20 steps (2 parallel). The
//!     trailing foot, on its forefoot pin while the landing foot rolls down on its heel
//!     (the one foot turned under control), turns freely until its ankle meets the
//!     −0.87 rad limit, and the forefoot then slides (horizontal force at friction,
//!     0.5 of the load). With a 1.29 m SLIP leg at 0.6 m/s it falls the same way after 8
//!     steps.
//!   - GRF: a full stance, smoothed over 30 ms, has the two humps of human walking (1.17–1.46
//!     W at 26–33 % of stance and 1.18–1.19 W at 69 %, a 0.77 W valley at 51–53 %); the
//!     largest raw values are 1.2–1.7 W (landing spikes of 2–4 W without the damping).
//!     Against the measured human stance of `tests/data/referenceGRF.sto` (a
//!     0.52 s stance of a 62 kg walker: a 1.86 W loading peak at 11 %, a 0.73 W valley at
//!     30 %, 1.01 W at 82 %; `gaitlab walk --reference-grf`, `experiments::reference_grf`)
//!     the mean of 19 stances (0.74 s: 1.25 W at 29 %, 0.78 W at 49 %, 1.18 W at 67 %)
//!     differs by 0.34 W RMS; at 1.0 m/s by 0.33 W, at 1.2 m/s by 0.45 W (1.66 W at
//!     30 %, 0.45 W at 53 %, 1.33 W at 73 %). The model's humps sit nearer mid-stance than
//!     the human's, and its loading peak is lower: the SLIP's leg force starts from zero at
//!     touchdown, where a heel strike loads at once. On Rapier's rigid contact the 1.2 m/s
//!     gait has its first peak at 11 % like the human's (1.29 W; RMS 0.33 W).
//!   - Neighbours: of 59 settings (0.6–1.2 m/s; 30/35/40 kN/m; 0.28/0.3/0.35 rad; foot point
//!     80/95 mm) 23 walk 20 steps (16 with `ky = 100`, 1 without the damping), 11 of 12 at
//!     0.6 and 12 of 15 at 0.8 m/s, none at 1.0 or 1.2; around 0.8 m/s (0.75/0.8/0.85 m/s ×
//!     32.5/35/37.5 kN/m × 0.35/0.375/0.4 rad × 80/87.5/95 mm) 74 of 77 walk 20 steps
//!     (`ky = 100`: 63). On the thesis's softer legs (13–25 kN/m) at these speeds the start
//!     pose puts the swing ankle past its 0.52 rad limit.
//!   - **Stopping** ([`WalkOptions::walk_and_stop`], `gaitlab walk --stop`, [`super::stop`]):
//!     the stopping step's foot centre goes to the foot placement estimator of the SLIP
//!     mass at the SLIP's touchdown, evaluated for a 50 ms load hand-over
//!     (`stop::fpe_after_handover`, Eqs. 6.1–6.9: 0.258 m ahead of the COM at the default
//!     gait, 7 mm short of the hand-over capture point, a step about 3 cm longer than the
//!     walk's; `StopPlacement::CapturePoint`, `--stop-at capture-point`, puts it at that
//!     capture point); from that touchdown a capture-point loop sets the horizontal
//!     acceleration and the shares (no leg released), brings the body to rest over the
//!     leading foot and then to the middle of the feet. After 2–16 steps of the default
//!     gait every stop ends standing still, at the FPE and at the capture point alike (at
//!     the FPE: HAT COM at 1.2 mm/s and 392/393 N on the two feet after most step counts,
//!     at most 4.2 mm/s, and 353/430 N after 2 steps; `tests/control_stop.rs`). On
//!     neighbouring gaits it ends standing in 7, 6, 7, 6 and 3 of 8 stops at the FPE and 8,
//!     7, 7, 4 and 6 of 8 at the capture point (0.6 m/s 30 kN/m; 0.6 m/s 0.28 rad; 0.8 m/s
//!     30 kN/m 0.35 rad 80 mm; 0.75 m/s 0.35 rad; 0.8 m/s 0.375 rad 87.5 mm): the failures
//!     come during the shift back, with both feet rocked onto their forefoot pads. The
//!     FPE evaluated at the touchdown itself (its impact taken as instantaneous, 0.224 m
//!     ahead) stopped 13 of 15 default walks and 29 of 40 neighbouring ones.
//!     Tried: an 80 ms hand-over with `k = 2/s` (one of 15 stops fell), 120 ms (one to two),
//!     a slower shift (2–3 s), hysteresis on the flat-foot test (0.5–2 N off, fewer stops),
//!     and a flat model for a nearly flat foot (no clear change).
//!   - **Starting from standing** ([`WalkOptions::starting_from_standing`], `gaitlab walk
//!     --from-standing`, [`super::start`]): the model stands still for 0.5 s with both
//!     feet flat on the SLIP's first double-stance foot points, then a pendulum reference
//!     (found by shooting: COP from under the body back onto the trailing foot in 0.3 s,
//!     held there, then onto the leading foot point in 50 ms) carries the HAT COM from rest
//!     to the SLIP's state at the trailing leg's lift-off, the shares the lever rule of that
//!     COP; the height joins the SLIP's by a quintic over the last 0.3 s; then the walk
//!     goes on. At the default gait (the body rests 4 cm ahead of the trailing foot point
//!     and sets off after 0.5 s; 0.74 s to the lift-off) it walks 3, 6, 10 and 20 steps
//!     within 4.4 mm of the references (torso within 0.0101 rad) and stops standing after
//!     each (`tests/control_stop.rs`); of four neighbouring 0.6 m/s gaits (30 kN/m; 0.28 rad;
//!     80 mm; 30 kN/m and 0.28 rad), two walk and stop after 3, 6 and 10 steps, one after 6
//!     and 10 but not 3, one walks but does not stop. The COP is held 6 cm behind the
//!     trailing foot point, or 7 or 8 cm where 6 cm cannot gather the gait's speed from
//!     rest: at 0.7 m/s (0.35 rad, from 6 cm) and 0.75 m/s (0.35 rad, from 8 cm) the model
//!     starts, walks and stops standing after 3, 6 and 10 steps, within 7.3 and 9.0 mm
//!     (`tests/control_stop.rs`;
//!     of two more 0.7–0.75 m/s gaits, one stops standing once in three, one walks without
//!     stopping). At 0.8 m/s there is no such reference even 8 cm back, and further back the
//!     standing pose puts the leading foot out of reach (the plan says which).
//!   - **Changing gait** ([`WalkOptions::gait_change`], [`GaitChange`], `gaitlab walk
//!     --start-speed V --start-on-default-slip --change-steps N`): the walk (and a start from
//!     standing) begins on one gait and goes to the walk's over N steps, the SLIP's speed,
//!     stiffness, leg angle, rest length and foot point linear in the step, each step on its
//!     own limit cycle ([`SlipGait::then`]). Measured from the default gait (`gaitlab walk
//!     --json` over these settings):
//!     - to 0.8 m/s at 0.35 rad (the gait a start from standing cannot reach): begun in
//!       motion, 20 steps within 6.3–7.6 mm over 2–6 change steps (over 1, it falls after
//!       4); from standing with a stop after 6, 10 and 14 steps, over 2–6 change steps 13
//!       of 15 walks walk and stop without falling, within 4.7–14.7 mm, 7 of them standing
//!       still within the second after the stop (under 1 cm/s) and the other 6 still
//!       settling at 1.0–2.7 cm/s (`tests/control_stop.rs`: 2 change steps, 10 steps).
//!     - to 1.0 m/s at 25 kN/m, 0.4 rad, 90 mm: from standing, 20 steps within 1 cm over 5
//!       and 9 change steps (9.7 and 6.4 mm; `tests/control_gait.rs`: 9), over 10 within
//!       14.8 mm; falls after 2–7 steps over 2, 3 and 7; over 4, 6 and 8 a step's SLIP has
//!       no walking cycle and the walk is refused, naming the step (on the straight path
//!       the cycles stop: followed by continuation in 5 mm/s steps at 26 kN/m and 0.42 rad,
//!       they end at 0.950 m/s, their mid-stance height falling from 1.233 m at 0.885 m/s to
//!       1.221 m, and resume at 1.010 m/s on a taller family, 1.255 m; none between).
//!       Stopping after 16 steps: stands over 9 and 10 change steps, over 5 stops still
//!       moving at 1.4 cm/s. Begun in motion, over 5, 9 and 10 steps it walks 20 steps (7.0,
//!       20.9 and 12.4 mm), over 2, 3 and 7 it falls after 3–12: the 1.0 m/s gait itself is
//!       the fragile part.
//!     - to the 1.2 m/s gait below: every change over 3–12 steps crosses SLIPs without a
//!       walking cycle (0.96 m/s, 26 kN/m, 0.42 rad among them); over 4 it falls after 2.
//!     - during a walk ([`Walker::change_gait`], the plugin's `ChangeGait` message): the
//!       steps after the one under way (and after the one a planned swing lands in) go to
//!       the new gait. On the default gait, told to walk at 0.8 m/s (0.35 rad) after
//!       touchdown 4 over 2–5 steps and back to 0.6 m/s after touchdown 12 over 2–5, 12 of
//!       the 16 walks reach touchdown 20, within 6.7–13.5 mm, at 0.794–0.803 m/s between
//!       the changes; the 4 others fall three steps into the slowing (at touchdown 15), 3
//!       of them slowing over 4 steps (`tests/control_gait.rs`: 4 and 5 steps, 6.9 mm).
//!     - from standing to 1.2 m/s (`examples/speed_up_to_1_2.rs`): on the default gait,
//!       changed to the 1.0 m/s gait over 5 steps, then at touchdown 8 told to change to
//!       [`GaitSpec::fast`] over 4, double stances split like the SLIP legs: the walk of
//!       [`WalkOptions::fast_from_standing`], told while walking (30 touchdowns within
//!       8.5 mm). With parallel forces and the earlier 1.2 m/s gait (20 kN/m, foot point
//!       110 mm): 30 touchdowns at 6.8–21.7 mm per step; of 81 settings around that gait
//!       (rest length 1.25–1.27 m × 18–22 kN/m × 0.48–0.52 rad × foot point 100–120 mm) 22
//!       walked to touchdown 40 this way, the nearest within 13.5 mm from 3 steps after the
//!       change on; stiffer COM loops on that path (`kx` 100/400, `dx` 20/40, `ky` 400/900,
//!       `dy` 40/60) made it worse.
//!       Tried and not kept: changing back to the starting gait over the same number of
//!       steps before a stop: at 0.8 m/s 4 of 8 stops stood and 2 fell (6 and 1 without);
//!       at 1.0 m/s the COM error grew to 11–21 mm.
//!   - **1.0 m/s** walks on softer, longer-legged SLIPs: at 25 kN/m, 0.4 rad, foot point
//!     90 mm (a 0.49 m step every 0.49 s, 122 steps/min, near human cadence) 20 steps and
//!     on past 60, each through a double stance, COM within 5.9 mm (RMS 2.3 mm), torso
//!     within 0.011 rad, pads 18.6/8.8 mm (`tests/control_gait.rs`); but a commanded knee
//!     exceeds its limit in 9.0 % of the control steps (mostly the trailing knee in double
//!     stance; hip and ankle 0.9 %; 4.5 % of the knee commands, 95th percentiles 178/237/88
//!     N m, 2.2/3.0/1.1 N m/kg). 12 of 18 settings around it (22.5/25/27.5 kN/m ×
//!     0.375/0.4/0.425 rad × 85/90/95 mm) walk 20 steps (5 with `ky = 100`), 10 of them
//!     within 1 cm.
//!   - **1.2 m/s** walks on a soft SLIP whose foot point is near the forefoot pad (rest
//!     length 1.26 m, 20 kN/m, 0.5 rad, 110 mm: a 0.62 m step every 0.51 s, 117 steps/min,
//!     84 ms of double stance): 20 steps and on past 60, each through a double stance,
//!     torso within 0.023 rad, pads 20.2/9.7 mm (under 22.8/13.2), but the COM only within
//!     26.4 mm of the SLIP (RMS 6.8 mm; the 26.4 mm is the second step's, after the start in
//!     motion, and each step from the fifth on is within 9–21 mm over 40 steps,
//!     `max_com_tracking_error_by_step_m` of the summary; with `ky = 100` 38.9 and
//!     24.4 mm at foot point 120 mm), against the issue's 1 cm (`tests/control_gait.rs`). The COM sags in each
//!     double stance while a knee command is over its 240 N m limit: a knee in 20 % of the
//!     control steps, the hip in 8 % (10.2 and 6.7 % of the knee and hip commands; medians
//!     71/38/9 N m, 95th percentiles 260/362/108 N m, 3.3/4.5/1.4 N m/kg, up to 1206 N m).
//!     The gait is crouched (stance knee 0.8–1.4 rad) and the stance foot rolls onto its
//!     forefoot pad early in single stance (a flat trailing foot cannot reach the SLIP's
//!     lift-off point: at the lift-off the reference hip is 0.924 m from that
//!     ankle, and the leg is 0.884 m long; 0.889 m at 1.0 m/s, 0.876 m at 0.6 m/s);
//!     the free foot of the one-pin model then turns on until the ankle meets its −0.87 rad
//!     limit, where the control model no longer matches the body (the second step, traced:
//!     the stance foot rocks on its heel pad alone for the first 240 ms of the 380 ms single
//!     stance, its ankle at the 0.52 rad dorsiflexion limit for 140 ms of them, is flat for
//!     30 ms, then on its forefoot pad alone; over the last 110 ms the ankle turns from 0.28
//!     to −0.87 rad while the knee folds from 0.96 to 1.21 rad with the HAT on its
//!     reference; in the double stances the trailing knee is asked 400–800 N m and the COM
//!     sags by up to 26 mm). On Rapier's rigid contact
//!     the same gait sags alike (23.6 mm), so it is the legs', not the pads'. GRF, 30 ms
//!     smoothing: humps of 1.45–1.91 W at 14–30 % and 1.32–1.42 W at 75 % of stance, a
//!     0.36–0.44 W valley (humans at this speed: about 1.1–1.2 W and 0.7 W). 12 of 33
//!     settings around it (rest length 1.26/1.27 m × 18/20/21 kN/m × 0.5/0.52 rad × 110/120/
//!     130 mm) walk 20 steps, all 25–38 mm from the SLIP; of 288 at 1.15 and 1.2 m/s
//!     (rest length 1.25/1.26/1.27 m × 18/20/22/25 kN/m × 0.45/0.5/0.55 rad × 100–130 mm)
//!     14 do, none nearer than 21.4 mm (1.15 m/s, 1.27 m, 18 kN/m, 0.5 rad, 120 mm), all
//!     at 0.5 rad and 18–20 kN/m. Stiffer SLIPs give a 0.31 s step
//!     (194 steps/min) whose 0.2 s swing needs 1000+ N m at the hip (best: 7 steps); foot
//!     points of 60–90 mm land the leading leg near full extension on its forefoot (best:
//!     12 steps, the double-stance model near-singular, 10⁴ N m asked for). Tried and not
//!     kept: a double-stance sharing that holds a torque over its limit at the limit in
//!     place of a share row (1.2 m/s fell after 4 steps: moving load onto the just-landed,
//!     bouncing foot), and, in single stance on the forefoot, the foot's angle commanded
//!     (a heel rise that keeps the knee at 0.1–0.6 rad) in place of the HAT's x (every
//!     gait fell within 1–4 steps, the COM running 15 mm ahead of the SLIP by the
//!     touchdown); in single stance on one pin, the stance ankle's acceleration commanded
//!     off its plantarflexion limit (a 0.1–0.3 rad guard) in place of the HAT's x (1.2 m/s
//!     fell after 2–16 steps or drifted to 29 mm; 1.0 m/s fell at a 0.2 rad guard); the same
//!     foot's rotation as a soft task traded against the HAT's x (least squares over the
//!     one-parameter family of solutions that meet every other row, weights 0.03–1
//!     (m/s²)/(rad/s²), foot PD 0–400 /s²: the stance knee no longer folds, but the COM runs
//!     12 mm ahead and 1.2 m/s fell within 1–3 steps); both feet rolling in double stance,
//!     the leading one to flat and the trailing one heel-up as far as its leg needs to
//!     reach the reference hip with the knee flexed 0.2–1.0 rad (their two rows in place of
//!     the vertical and the moment share; on two pins the vertical loads follow from the
//!     motion, so the SLIP's hand-over is lost: 1.2 m/s fell after 3 steps, the default
//!     gait walked 20 steps but 43–135 mm from the SLIP, and at 0.5 ms steps only with a
//!     0.7 rad knee); the trailing foot, when it is the one foot rolled, turned to that heel
//!     rise (knee 0.3–0.9 rad) instead of flat (no change: 1.2 m/s 26.4–26.5 mm from the
//!     SLIP, and at 0.5 ms steps the default gait still falls after 3 steps); a
//!     lift-off forced 20–80 ms after the SLIP releases a still-loaded trailing leg (the
//!     default gait at 0.5 ms steps then walked at 40 ms, 24.6 mm from the SLIP, and fell
//!     at 20 and 80 ms; nothing changed at 1 ms); a forward torso lean ([`GaitSpec::torso_lean`], 0.05–0.2 rad), which
//!     carries the hips 2–7 cm back toward the trailing foot (0 of 48 settings at 1.2 m/s
//!     walked: mid-stance the stance ankle now meets its 0.52 rad dorsiflexion limit; at
//!     0.6 m/s leans of 0.05–0.2 rad walk 20 steps within 3.0–4.4 mm, the torso within
//!     0.012 rad of its lean, `tests/control_gait.rs`). Tilting the swing foot toe-down
//!     at mid-swing (0.2–0.4 rad) let more of the stiffer gaits start (30 of 54 against
//!     11) but none walk further.
//!     Why the single-stance foot leaves flat: the COP the flat-foot control model needs
//!     (both pads pinned, solved at every single-stance step of the walk as if the foot were
//!     flat) lies 0.044–0.158 m ahead of the ankle (5th–95th percentile) at 0.6 m/s, 3.3 cm
//!     past the pads at the 95th percentile, but −0.14 to 0.24 m at 1.2 m/s, 6 cm past them
//!     on average and 13.6 cm at the 95th percentile: 6–13 cm ahead of the forefoot pad late
//!     in single stance and 5–15 cm behind the heel pad early in it (the pad centres are
//!     0.015 m behind and 0.133 m ahead of the ankle). The swing leg's inertia does it: the
//!     horizontal force the 12.9 kg swing leg puts on the hip in single stance (from the
//!     control model's solution, its hip force with no ground force) spans −263 to 145 N
//!     (5th–95th percentile) at 1.2 m/s against −86 to 66 N at 0.6 m/s; the stance foot's
//!     horizontal ground force, −174 to 259 N against −107 to 56 N. The SLIP has no such
//!     force; 200 N at the hip, about 0.9 m up, under about 700 N of load moves the COP by
//!     roughly 0.25 m. Tried after that and not kept: the stance foot on its forefoot pin
//!     with the knee held (a PD on its angle, 25–1600 /s²) in place of the HAT's height, the
//!     thesis's own UtS mapping (Sec. 5.4.3 drops Eq. 5.41 in toe-off): 1.2 m/s fell within
//!     1–3 steps and the default gait after 5; the one-pin foot's rotation as a soft task
//!     traded against the torso angle (as against the HAT's x above): holding the foot needs
//!     a torso angular acceleration 0.4 times the foot's, 60–500 rad/s², and 400–5000 N m,
//!     and 1.2 m/s fell within 1–2 steps; a periodic correction of the COM's x reference
//!     learned from step to step (the bounded solution of the linear inverted pendulum `x −
//!     ẍ/ω₀² = c` over one step period, ω₀ 3–4 /s, c the excess COP above, gains 0.1–0.5,
//!     smoothed over 30–60 ms, without its mean): corrections of 1.3–6 mm made 1.2 m/s fall
//!     within 3–5 steps and 1.0 m/s within 5–7 (without the correction's acceleration term
//!     1.0 m/s walked 20 steps, but 108 mm from the SLIP), and the excess did not shrink;
//!     tracking the whole-body COM instead of the HAT's (its x and z rows the whole-body
//!     COM's, the SLIP's rest length its height, 1.02–1.04 m, the swing's hip reference the
//!     measured HAT's offset and rate from the SLIP): the first step within 6 mm, then the
//!     COM ran 17 mm ahead in the next single stance on one pin, and of 108 settings (0.6 and
//!     0.8 m/s, 25–45 kN/m, 0.3–0.4 rad, foot point 60/95 mm) none walked more than 7 steps.
//!   - **1.2 m/s within 1 cm** ([`WalkOptions::fast_from_standing`], `gaitlab walk --gait
//!     fast`, `tests/control_gait.rs`): the model stands, starts on the default gait,
//!     changes to the 1.0 m/s gait ([`GaitSpec::brisk`]) over 5 steps and, after gait step 8,
//!     to [`GaitSpec::fast`] over 4 ([`PlannedChange`]): rest length 1.26 m, 21 kN/m,
//!     0.5 rad, foot point 90 mm (a 0.62 m step every 0.51 s, 117 steps/min, 77 ms of double
//!     stance), its double stances split like the SLIP legs. Measured (`gaitlab walk --gait
//!     fast --steps 40 --json`): 40 steps, each through a double stance, the HAT COM within
//!     8.5 mm of its reference from standing to the end (RMS 2.8 mm; the steps at 1.2 m/s
//!     within 4.1–7.7 mm), 1.200 m/s from touchdown 13 on (`touchdowns` of the summary),
//!     torso within 0.015 rad, pads 19.9/9.3 mm (heel/forefoot, under 22.8/13.2). 200 steps
//!     stay within 9.4 mm; it falls at step 212 (that touchdown 18 ms late, the torso
//!     pitched back 0.6 rad within 0.5 s; over the steps before, the trailing ankle's angle
//!     at touchdown wanders between −0.25 and −0.58 rad). The same walk at 0.5 ms steps:
//!     30 steps within 8.7 mm. Torques are not human: 95th percentiles 1.69/2.88/1.23 N m/kg
//!     (hip/knee/ankle), the trailing knee of a double stance 3.61 N m/kg and over its
//!     240 N m limit in 21.5 % of those steps (3.5 % of all knee commands). GRF (30 ms
//!     smoothing, 40 stances): humps of 1.47 W at 23 % and 1.37 W at 74 % of stance, a
//!     0.51 W valley at 52 %, 0.37 W RMS from the measured human stance. On Rapier's rigid
//!     contact the same walk goes 30 steps within 22.6 mm (RMS 2.9 mm); on Table A.2's
//!     Hunt–Crossley points it falls after one step; `--stop` after 30 steps falls in the
//!     stop (at the FPE and at the capture point). **Fragile**: the gait and the route were
//!     found by scanning. Of 144 gaits around it (rest length 1.255–1.265 m × 20.5–22
//!     kN/m × 0.49–0.51 rad × foot point 80–95 mm) on this route 3 walk 100 steps (within
//!     8.5–9.5 mm), the rest fall after 11–89; of 16 routes to it (told at touchdown 7–10,
//!     over 3–6 steps) 5 walk 60 steps and only this one within 1 cm; longer SLIP legs
//!     walk no further and no lighter on the knees there: of 144 gaits at rest length
//!     1.27–1.30 m (× 19–25 kN/m × 0.46–0.54 rad × foot point 70–110 mm) on this route 54
//!     have no limit cycle to change to and none walks 40 steps; the 24 that walk 15 or
//!     more have knee 95th percentiles of 2.54–7.72 N m/kg (the furthest, 30 steps, at
//!     1.27 m, 19 kN/m, 0.54 rad, 90 mm: 2.98); a first change over
//!     6 steps crosses a SLIP without a walking cycle (0.93 m/s, 26.7 kN/m, 0.38 rad); begun
//!     in motion on the default gait, every route falls at touchdown 9 or 10, on the 1.0 m/s
//!     gait. On the same route, 1.15 m/s (rest
//!     length 1.27 m, 20 kN/m, 0.5 rad, 80 mm) walks 100 steps within 8.5 mm, and begun in
//!     motion 40 steps, within 2.3–7.4 mm from the fifth on (35.8 mm in the second). What
//!     made 1.2 m/s reachable: the SLIP-leg split in double stance (with parallel forces
//!     the route walks 30 steps 6.8–21.7 mm from the SLIP, `examples/speed_up_to_1_2.rs`
//!     before this gait) and a foot point 90 mm ahead of the ankle instead of 110 mm.
//!   - What the contact model changes, same walk (`gaitlab walk --steps 20 --contact
//!     …`): on Rapier's own rigid contact at the pad spheres (`WalkOptions::rigid_contact`,
//!     loads read back from the solver's impulses; there is no pad mode there, so the
//!     contact-mode damping is off: with it 42 of 73 gaits walked, without 55, at
//!     `ky = 100`) it walks the 20 steps with the COM within 3.1 mm (RMS 1.0 mm) and goes
//!     on past 40 steps, saturating by at most 478 N m, but the sensed loads flicker
//!     between zero and full from one step to the next and the peak vertical force is
//!     3.7 W; on Table A.2's Hunt–Crossley points (with the contact-mode damping) it falls
//!     after 5 steps (2.75 s), the points sunk 26–48 mm (before the damping: after 4 steps,
//!     34–49 mm), and at the 1.2 m/s gait above after 2; on Eq. 3.2's regularised friction
//!     (`stiction: None`) after 3 steps (1.5 s). Over a scan of 73 settings (0.8, 1.0 and
//!     1.2 m/s; stiffness 30/35/40 kN/m; spread 0.28/0.3/0.35 rad; foot point 65/80/95 mm)
//!     66 walk 20 steps on rigid contact (24 of 24 at 0.8 m/s, 22 of 22 at 1.0, 20 of 27 at
//!     1.2; 55 with `ky = 100`). At 1.2 m/s on rigid contact (30 kN/m, 0.3 rad, foot point
//!     95 mm; `tests/control_gait.rs`): 21 steps, each through a double stance, COM within
//!     6.2 mm (RMS 3.1 mm), torso within 0.018 rad, saturation up to 545 N m, at a 0.37 m
//!     step of 0.31 s.
//!   - Pad damping: Table B.1's damping read as Eq. 4.1's `a` in s/m (the table calls it
//!     dimensionless) loses 1.9 % of the loading work in a heel-pad load cycle at 0.2 m/s
//!     (`gaitlab heel-drop`), where Sec. 4.5 reports 21–37 % for the tuned sphere; 21–37 %
//!     at 0.2 m/s needs `a` = 0.79–1.53 s/m (`--fit-damping`). The pads keep Table B.1's
//!     value. Scaling both pads' damping by 24 (37 % at 0.2 m/s) with the contact-mode
//!     damping walked 18 of 59 settings against 16; without it, scaling by 12–150 walked
//!     1–13.
//!   - Tried and not kept (before the contact-mode damping; the numbers are from then):
//!     - a start 20 ms after a touchdown: the trailing ankle starts at its limit;
//!     - a heel rise in double stance (the trailing foot a `LegTask::Rolling` about its
//!       forefoot pad once its heel unloads, 0.35 rad by the SLIP's lift-off): the loads
//!       chattered between 0 and 3300 N from the first double stance;
//!     - holding a single-stance COP that leaves the foot at the pad edge in place of
//!       the torso-angle task (the COP manipulation of Fig. 7.2): the foot flipped
//!       within 0.1 s; the same with the foot pinned flat whenever its pads are within
//!       1–2 mm of the ground and the COP kept 20–50 N inside a pad: the torso pitched
//!       away, 2–3 steps;
//!     - modelling the single-stance foot as flat whenever it is loaded: falls after
//!       2–4 steps;
//!     - turning a single-stance foot on one pad back to flat by its own row in place of
//!       the torso-angle task: every setting fell within 0.38 s (the first stance foot
//!       is on its forefoot from the start);
//!     - landing 0, 1, 5 or 8 mm deep instead of 3 mm: 2–12 steps;
//!     - hysteresis on the flat-foot test: the default setting then falls after 3–5
//!       steps;
//!     - a first-order low-pass on the commanded torques (gain 0.5 or 0.3 per step), or on
//!       the measured COP of a one-pin foot (0.2 or 0.05 per step): no better;
//!     - damping the pins in the control model (`J q̈ = −J̇v − K J v`, 50 or 150 /s) in
//!       place of the joint-space contact-mode damping: 0 of 10 settings walked;
//!     - the landing leg's share floored at its measured load after touchdown: 0 of 10;
//!     - a stopping step placed by the planar foot placement estimator of the whole
//!       body (Eqs. 6.1–6.9; at 0.6 m/s it put the foot 0.21 m ahead of the COM), the
//!       COM reference then decelerated by a quintic to rest behind that foot and the
//!       shares set from the COP the deceleration needs (x − h ẍ / g): the landed foot
//!       carried only 50–200 N while the trailing foot, on its toe, carried the rest;
//!       the COM overshot its rest point by 9 cm and the model fell 1 s after the
//!       stopping touchdown. Without the contact-mode damping the capture stop fell too,
//!       both open-loop (the COM reference integrated once from the touchdown) and closed
//!       on the measured capture point, within 0.5 s of the stopping touchdown: the landed
//!       foot bounced off its pads and rocked onto its heel.
//!       `steps_completed` counts touchdowns.
//! - Also tried and not kept: chaining steps quasi-statically (after the shift,
//!   the HAT COM moved over the leading ankle in 1.2–1.6 s, then the
//!   trailing leg unloaded and swung 0.15 m past the stance ankle). With the
//!   ground-moment sharing kept through the pause and the unloading (the
//!   hip-torque row made the hip torques jump from ±32 to ≈ 0 N m), the
//!   unloading ran smoothly to ≈ 90 % but the trailing foot unloaded toe
//!   first, onto its heel, while the whole-body COM sat over the stance
//!   foot's heel (the trailing leg holds it ≈ 1–2 cm behind the HAT COM);
//!   the stance forefoot then unloaded, the stance foot switched between the
//!   flat and the one-pin model every few steps, the load chattered
//!   (0–1735 N) and the model fell. Moving the reference 1–4 cm further
//!   forward did not save it.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

use nalgebra::{DVector, Point3};

use super::feedback::{self, LegTask, ModelMap, Sharing, TorsoTarget};
use super::gait::{CycleStep, GaitSample, GaitSpec, SlipGait};
use super::gait_metrics::{self, ContactCounter};
use super::phase::{Phase, PhaseMachine, Transition};
use super::start::{GaitStart, StartParams};
use super::stop::{self, CaptureCommand, CaptureStop, MassState, StopParams, StopPlacement};
use super::swing::{self, FootSwing, SwingTrajectory, min_jerk};
use super::torques::{LegPhase, RunTorques, TorqueStats};
use super::{ControlError, Gains, Result};
use crate::dynamics::Dynamics;
use crate::model::{LoadOptions, Model, StartPose, load_file};
use crate::sim::GroundKind;
use crate::sim::dim2::World;

/// What the runner does.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub enum Scenario {
    /// Stand still.
    Stand,
    /// Stand, then at `release_s` start unloading `leg` over `unload_s`, lift
    /// it (hip flexion `lift_hip`, knee flexion `lift_knee`, rad) in `swing_s`
    /// and stand on the other leg.
    OneLeg { leg: usize, release_s: f64, unload_s: f64, swing_s: f64, lift_hip: f64, lift_knee: f64 },
    /// One step and stop: unload and lift `leg` as in `OneLeg`, swing it so
    /// its heel lands `step_length` ahead of the stance ankle at the end of
    /// `swing_s`, then load it and move the COM reference to the middle of
    /// the new base of support over `shift_s` (gait initiation and
    /// termination in one step).
    Step { leg: usize, release_s: f64, unload_s: f64, swing_s: f64, step_length: f64, shift_s: f64 },
    /// Walk on the SLIP's limit cycle, started already at speed at mid single stance (the
    /// stance foot flat on its foot point, the other leg mid-swing, the body moving with
    /// the SLIP mass), or from standing with [`WalkOptions::start_standing`].
    Walk(GaitSpec),
}

impl Scenario {
    /// `(leg, release_s, unload_s, swing_s)` of a scenario that lifts a leg.
    fn lift(&self) -> Option<(usize, f64, f64, f64)> {
        match *self {
            Scenario::Stand | Scenario::Walk(_) => None,
            Scenario::OneLeg { leg, release_s, unload_s, swing_s, .. } | Scenario::Step { leg, release_s, unload_s, swing_s, .. } => {
                Some((leg, release_s, unload_s, swing_s))
            }
        }
    }
}

/// Options of [`run`].
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct WalkOptions {
    pub urdf: PathBuf,
    pub duration_s: f64,
    pub dt: f64,
    pub gains: Gains,
    pub scenario: Scenario,
    /// Start posture: ankle joint behind the hip (m), knee angle (negative
    /// is flexion, rad), both legs.
    pub ankle_back: f64,
    pub stance_knee: f64,
    /// Record a time series every this many steps (0: none).
    pub sample_every: usize,
    /// The world's stiction model (default: the elastic anchor,
    /// `contact::Stiction::default()`); `None` leaves Eq. 3.2's velocity-regularised
    /// friction, on which the feet creep.
    pub stiction: Option<crate::contact::Stiction>,
    /// Replace every pad's contact law and parameters with these (centres and radii
    /// kept), e.g. `PadParams::HUNT_CROSSLEY` for Table A.2's point contacts.
    #[serde(skip)]
    pub pads: Option<crate::model::pads::PadParams>,
    /// Leave the pads to Rapier's own rigid contact (the baseline of issue 6): no
    /// contact hook, the loads read back from the solver's impulses.
    pub rigid_contact: bool,
    /// End a walk standing: stop in the double stance of this touchdown ([`super::stop`]).
    pub stop: Option<WalkStop>,
    /// Begin a walk from quiet standing in the SLIP's double-stance stance instead of in
    /// motion ([`super::start`]).
    pub start_standing: Option<StartParams>,
    /// Begin a walk on another gait and change to the walk's over some steps.
    pub gait_change: Option<GaitChange>,
    /// Later changes of gait, planned with the walk, in order of their steps.
    pub planned_changes: Vec<PlannedChange>,
    /// How a walk's double stances split the load between the feet.
    pub double_stance_forces: DoubleStanceForces,
}

/// How a walk on the SLIP splits each double stance's ground force between the feet
/// (the module docs, "Double-stance forces"). Both give each foot the SLIP leg's share of the
/// vertical load and set the centres of pressure alike.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DoubleStanceForces {
    /// The feet's forces parallel ([`Sharing::GroundWrench`]): walks the widest range of
    /// gaits tried, 1.2 m/s among them.
    #[default]
    Parallel,
    /// Each foot's force leaning like its SLIP leg, toward the mass
    /// ([`Sharing::SlipLegs`]): lower hip torques and COM errors from 0.6 to 1.0 m/s;
    /// 1.2 m/s gaits begun in motion fall with it, [`WalkOptions::fast_from_standing`]
    /// walks with it.
    SlipLegs,
}

/// A walk's first steps on another gait: step 0 (and a start from standing) on `from`,
/// then `steps` steps whose SLIP parameters, speed and foot point go linearly from
/// `from`'s to the walk's, each step on its own limit cycle ([`SlipGait::then`]). The
/// torso lean and the landing are the walk's throughout. A stop is made from the walk's
/// gait: changing back to `from` before it stood after fewer stops (see `control::walk`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GaitChange {
    pub from: GaitSpec,
    pub steps: usize,
}

/// A change of a walk's gait planned with it: after gait step `after_step`, the SLIP goes
/// to `to` over `steps` steps, as [`Walker::change_gait`] does during a walk (the plan
/// that call makes while step `after_step` is under way, to the rounding of the cycle
/// searches).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PlannedChange {
    pub after_step: i64,
    pub to: GaitSpec,
    pub steps: usize,
}

/// The most steps a change of gait is spread over (each is one limit-cycle search).
pub const MAX_CHANGE_STEPS: usize = 100;
const CHANGE_STEPS_EXPECTED: &str = "a whole number of steps from 1 to 100";

impl GaitChange {
    /// The gait of step `n` of a walk on `to`.
    fn spec(&self, to: &GaitSpec, n: i64) -> GaitSpec {
        let w = (n as f64 / self.steps.max(1) as f64).clamp(0.0, 1.0);
        let mix = |a: f64, b: f64| a + (b - a) * w;
        let f = &self.from;
        GaitSpec {
            speed: mix(f.speed, to.speed),
            rest_length: mix(f.rest_length, to.rest_length),
            stiffness: mix(f.stiffness, to.stiffness),
            leg_angle: mix(f.leg_angle, to.leg_angle),
            foot_point: mix(f.foot_point, to.foot_point),
            roll_radius: mix(f.roll_radius, to.roll_radius),
            ..*to
        }
    }
}

/// When and how a walk stops.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct WalkStop {
    /// The touchdown to stop on, counted as `steps_completed`: that step is lengthened to
    /// where the capture point will be.
    pub step: usize,
    pub params: StopParams,
}

impl Default for WalkOptions {
    fn default() -> Self {
        WalkOptions {
            urdf: PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/sagittal11.urdf")),
            duration_s: 2.0,
            dt: 1e-3,
            gains: Gains::sampled(),
            scenario: Scenario::Stand,
            ankle_back: 0.06,
            stance_knee: -0.3,
            sample_every: 0,
            stiction: Some(crate::contact::Stiction::default()),
            pads: None,
            rigid_contact: false,
            stop: None,
            start_standing: None,
            gait_change: None,
            planned_changes: Vec::new(),
            double_stance_forces: DoubleStanceForces::Parallel,
        }
    }
}

impl WalkOptions {
    /// Walking `steps` steps on the SLIP gait `spec` ([`Scenario::Walk`]) with
    /// [`Gains::walking`], from a start already moving: `steps` SLIP steps (of the change
    /// of gait, if any) and 0.1 s.
    pub fn walk(spec: GaitSpec, steps: usize) -> Result<Self> {
        WalkOptions::default().walking(spec, steps)
    }

    /// [`WalkOptions::walk`] with these options' model (the SLIP's mass, and so its step
    /// period, is the model's HAT mass), contact settings and change of gait.
    pub fn walking(self, spec: GaitSpec, steps: usize) -> Result<Self> {
        let mut o = WalkOptions { scenario: Scenario::Walk(spec), gains: Gains::walking(), ..self };
        o.duration_s = walk_gait(&o)?.step_start(steps as i64).0 + 0.1;
        Ok(o)
    }

    /// [`WalkOptions::walking`] begun from quiet standing ([`super::start`]): half a second
    /// standing still, the start, then `steps` steps.
    pub fn starting_from_standing(self) -> Result<Self> {
        let params = StartParams::default();
        let mut o = WalkOptions { start_standing: Some(params), ..self };
        o.duration_s += STANDING_BEFORE_START_S + plan_start(&walk_gait(&o)?, params)?.0.duration();
        Ok(o)
    }

    /// The walk at 1.2 m/s ([`GaitSpec::fast`]) from quiet standing, `steps` steps in all:
    /// it starts on the default gait, changes to [`GaitSpec::brisk`] over 5 steps, after
    /// gait step 8 to the fast gait over 4, and splits its double stances like the SLIP legs
    /// ([`DoubleStanceForces::SlipLegs`]). What it measures is in the module docs ("1.2 m/s
    /// within 1 cm").
    pub fn fast_from_standing(self, steps: usize) -> Result<Self> {
        self.on_the_way_to_fast().walking(GaitSpec::brisk(), steps)?.starting_from_standing()
    }

    /// The gaits and double-stance forces of [`WalkOptions::fast_from_standing`], for a walk
    /// on [`GaitSpec::brisk`] begun from standing (`walking` or `walking_and_stopping`, then
    /// `starting_from_standing`).
    pub fn on_the_way_to_fast(self) -> Self {
        WalkOptions {
            gait_change: Some(GaitChange { from: GaitSpec::default(), steps: 5 }),
            planned_changes: vec![PlannedChange { after_step: 8, to: GaitSpec::fast(), steps: 4 }],
            double_stance_forces: DoubleStanceForces::SlipLegs,
            ..self
        }
    }

    /// [`WalkOptions::walk`] that stops on its last touchdown and stands: `steps` step
    /// periods, the stop's hand-over, settling and shift, then a second of standing.
    pub fn walk_and_stop(spec: GaitSpec, steps: usize) -> Result<Self> {
        WalkOptions::default().walking_and_stopping(spec, steps)
    }

    /// [`WalkOptions::walking`] that stops on its last touchdown, as [`WalkOptions::walk_and_stop`].
    pub fn walking_and_stopping(self, spec: GaitSpec, steps: usize) -> Result<Self> {
        let params = StopParams::default();
        let mut o = self.walking(spec, steps)?;
        o.duration_s += params.duration() + STANDING_AFTER_STOP_S;
        o.stop = Some(WalkStop { step: steps, params });
        Ok(o)
    }

    /// Gait initiation, one step of the right leg and stop, at the parameters that work
    /// (see the module docs): 0.15 m step, knee −0.6 rad stance, 0.6 s swing, 0.8 s shift,
    /// 4 s in all.
    pub fn one_step() -> Self {
        WalkOptions {
            duration_s: 4.0,
            scenario: Scenario::Step { leg: 1, release_s: 0.5, unload_s: 0.5, swing_s: 0.6, step_length: 0.15, shift_s: 0.8 },
            stance_knee: -0.6,
            ..WalkOptions::default()
        }
    }
}

/// One logged instant.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct WalkSample {
    pub t: f64,
    pub com: [f64; 2],
    pub com_ref: [f64; 2],
    pub torso: f64,
    pub torso_ref: f64,
    /// Vertical and horizontal (+x) ground force on each foot (N), left then right.
    pub loads: [f64; 2],
    pub horizontal: [f64; 2],
    /// `[heel, forefoot]` vertical pad loads of each foot (N).
    pub pads: [[f64; 2]; 2],
    pub tau: [[f64; 3]; 2],
    /// Measured `[hip, knee, ankle]` angles of each leg (rad), like `tau`.
    pub joints: [[f64; 3]; 2],
    /// Measured centre of pressure (world x, m) of each loaded foot.
    pub cop: [Option<f64>; 2],
    pub phase: Phase,
    /// The capture-point loop of a stop under way.
    pub capture: Option<CaptureCommand>,
}

impl WalkSample {
    /// The columns of [`WalkSample::csv_row`].
    pub fn csv_header() -> String {
        let mut cols = vec!["time_s".to_string()];
        for side in ["left", "right"] {
            cols.extend(["vertical_n", "horizontal_n", "cop_x_m"].map(|c| format!("{side}_{c}")));
        }
        for unit in ["rad", "nm"] {
            for side in ["left", "right"] {
                cols.extend(["hip", "knee", "ankle"].map(|j| format!("{side}_{j}_{unit}")));
            }
        }
        cols.join(",")
    }

    /// One CSV row: time, each foot's vertical and horizontal ground force and centre of
    /// pressure (empty while the foot is unloaded), then each leg's hip, knee and ankle
    /// angles and commanded torques.
    pub fn csv_row(&self) -> String {
        let mut out = format!("{:.4}", self.t);
        for k in 0..2 {
            let cop = self.cop[k].map_or(String::new(), |x| format!("{x:.5}"));
            out += &format!(",{:.3},{:.3},{cop}", self.loads[k], self.horizontal[k]);
        }
        for rows in [&self.joints, &self.tau] {
            for leg in rows.iter() {
                for v in leg {
                    out += &format!(",{v:.5}");
                }
            }
        }
        out
    }
}

/// A touchdown of a walk: when (s) and where the HAT COM was (world x, m).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct TouchdownAt {
    pub time_s: f64,
    pub hat_com_x_m: f64,
}

/// Summary; the issue's JSON keys plus what the tests need.
#[derive(Clone, Debug, serde::Serialize)]
pub struct WalkSummary {
    pub steps_completed: usize,
    pub fell: bool,
    /// Why the run stopped early (fall or controller failure), if it did.
    pub stop_reason: Option<String>,
    pub double_stance_phases: usize,
    pub single_stance_s: f64,
    /// HAT COM against the reference COM (the thesis tracks the torso COM).
    pub max_com_tracking_error_m: f64,
    /// The largest COM error of each step: entry 0 from the start to the first touchdown,
    /// entry k from touchdown k to the next; the last is the step under way.
    pub max_com_tracking_error_by_step_m: Vec<f64>,
    /// Each touchdown: its time and the HAT COM's x then, so the speed walked between any
    /// two is plain to see.
    pub touchdowns: Vec<TouchdownAt>,
    pub rms_com_tracking_error_m: f64,
    /// HAT COM speed, step length and cadence over the last [`STEADY_STEPS`] steps (all
    /// of them if fewer; none before two touchdowns).
    pub mean_speed_mps: Option<f64>,
    pub step_length_m: Option<f64>,
    pub cadence_steps_per_min: Option<f64>,
    /// Most separate ground contacts of one foot in one stance, read from its load as a
    /// force plate would ([`gait_metrics::ContactCounter`]): 1 for clean landings, 2 or
    /// more for touch-and-go.
    pub contacts_per_stance: usize,
    pub max_torso_error_rad: f64,
    pub peak_joint_torque_nm: BTreeMap<String, f64>,
    /// The commanded torques of each joint kind (`hip`, `knee`, `ankle`, both legs) over
    /// every control step, against the effort limits and human walking
    /// ([`super::torques`]).
    pub joint_torques: BTreeMap<String, TorqueStats>,
    /// The same by what the leg was doing (`single_stance`, `swing`,
    /// `double_stance_leading`, `double_stance_trailing`, `standing`: quiet standing, a
    /// start before it sets off, and a stop from its touchdown on; phases the run never
    /// entered are left out), each over both legs' control steps in that phase.
    pub joint_torques_by_phase: BTreeMap<String, BTreeMap<String, TorqueStats>>,
    /// Largest |commanded − applied| torque (saturation), N m.
    pub max_saturation_nm: f64,
    pub realtime_factor: f64,
    /// Simulated time over the wall time of the world's `advance` alone (Rapier's step;
    /// the pad and spring passes run in [`Walker::control`] and are not in it): no
    /// controller, however cheap, takes the walk past this rate on this engine.
    pub engine_realtime_factor: f64,
    pub body_weight_n: f64,
    pub simulated_s: f64,
    /// Mean total vertical pad force over the last 0.5 s, N.
    pub final_mean_vertical_force_n: f64,
    /// Deepest compression of each pad over the run (m), by pad name: to compare with the
    /// pad's physical thickness (its sphere radius bounds the model's).
    pub max_pad_compression_m: BTreeMap<String, f64>,
    /// The SLIP gait a walk follows.
    pub slip_gait: Option<GaitInfo>,
    /// How a walk's stop went, once its stopping step has touched down.
    pub stop: Option<StopSummary>,
    #[serde(skip)]
    pub samples: Vec<WalkSample>,
}

impl WalkSummary {
    /// The HAT COM's mean speed (m/s) from touchdown `from` to touchdown `to` (1-based,
    /// as `steps_completed` counts them), if the walk got that far.
    pub fn speed_between_touchdowns(&self, from: usize, to: usize) -> Option<f64> {
        let (a, b) = (self.touchdowns.get(from.checked_sub(1)?)?, self.touchdowns.get(to.checked_sub(1)?)?);
        (b.time_s != a.time_s).then(|| (b.hat_com_x_m - a.hat_com_x_m) / (b.time_s - a.time_s))
    }
}

/// A walk's stop ([`WalkOptions::walk_and_stop`]), its final values taken at the last
/// control step.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StopSummary {
    /// When the stopping step touched down (s).
    pub touchdown_s: f64,
    /// The stopping step's length, between the two feet's centres (m).
    pub step_length_m: f64,
    /// The capture point at that touchdown, ahead of the leading foot's centre (m).
    pub capture_point_ahead_of_lead_centre_m: f64,
    /// HAT COM speed (m/s) at the end of the run.
    pub final_com_speed_mps: f64,
    /// HAT COM x ahead of the middle of the two feet's centres (m) at the end.
    pub final_com_from_feet_middle_m: f64,
    /// Each foot's vertical load (N, left then right) at the end.
    pub final_loads_n: [f64; 2],
    /// Where the stopping step was aimed (a stop on a walk's first touchdown, whose swing
    /// was already under way at the start, is not aimed: then the hand-over capture point of
    /// the state at that touchdown).
    pub aimed: StopStep,
    /// Standing still on both feet at the end: HAT COM slower than 1 cm/s and each foot
    /// carrying a quarter to three quarters of the body weight.
    pub standing: bool,
}

/// Where a stopping step's foot centre was aimed, ahead of the SLIP mass at the SLIP's
/// touchdown: at the FPE if it was asked for and found, else at the capture point.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StopStep {
    /// The foot placement estimator's point (m), if used and found.
    pub fpe_ahead_of_com_m: Option<f64>,
    /// The capture point after the hand-over (m).
    pub capture_ahead_of_com_m: f64,
}

/// Timing and length of a SLIP walking gait.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GaitInfo {
    pub step_length_m: f64,
    pub step_period_s: f64,
    pub double_stance_s: f64,
    /// Time a leg has for its swing: one step less one double stance.
    pub swing_s: f64,
}

impl GaitInfo {
    pub fn of(g: &CycleStep) -> GaitInfo {
        let ds = g.liftoff_s - g.touchdown_s;
        GaitInfo { step_length_m: g.length(), step_period_s: g.period(), double_stance_s: ds, swing_s: g.period() - ds }
    }
}

/// `(q, v)` in the dynamics layout, read joint by joint (every joint of
/// sagittal11 is one-dof, its base chain included).
pub fn read_state(world: &World, d: &Dynamics) -> Result<(DVector<f64>, DVector<f64>)> {
    let mut q = d.neutral_configuration();
    let mut v = DVector::zeros(d.nv());
    for s in &d.layout().slots {
        match s.nv {
            0 => {}
            1 => {
                let (x, rate) = world.joint_position_velocity(&s.name)?;
                q[s.q_offset] = x;
                v[s.v_offset] = rate;
            }
            _ => return Err(ControlError::Model(format!("joint '{}' is not one-dof", s.name))),
        }
    }
    Ok((q, v))
}

/// Pad telemetry per foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootLoads {
    /// Vertical load of each foot (N).
    pub load: [f64; 2],
    /// Centre of pressure (world x) of each loaded foot.
    pub cop: [Option<f64>; 2],
    /// Horizontal (+x) ground force on each foot (N).
    pub horizontal: [f64; 2],
    /// `[heel, forefoot]` vertical load of each foot (N).
    pub pads: [[f64; 2]; 2],
}

/// Per-foot vertical load (N) and centre of pressure (world x) from pad telemetry.
pub fn foot_loads(world: &World) -> FootLoads {
    let mut load = [0.0; 2];
    let mut horizontal = [0.0; 2];
    let mut moment = [0.0; 2];
    let mut pads = [[0.0; 2]; 2];
    for (pad, f) in world.pads.iter().chain(&world.rigid_pads).zip(world.pad_forces()) {
        let leg = if pad.name.contains("_l_") {
            0
        } else if pad.name.contains("_r_") {
            1
        } else {
            continue;
        };
        let fz = f.force().z.max(0.0);
        load[leg] += fz;
        horizontal[leg] += f.force().x;
        moment[leg] += fz * f.point.x;
        pads[leg][if pad.name.contains("heel") { 0 } else { 1 }] += fz;
    }
    let cop = [0, 1].map(|k| (load[k] > 1.0).then(|| moment[k] / load[k]));
    FootLoads { load, horizontal, cop, pads }
}

/// Toe-up foot angle at heel strike (rad), relative to flat.
const HEEL_STRIKE_TOE_UP: f64 = 0.15;

/// Pad load (N) above which a pad counts as loaded for the flat-foot model.
const PAD_LOADED_N: f64 = 5.0;

/// Loads the model and builds its dynamics.
pub fn load_model(o: &WalkOptions) -> Result<(Model, Dynamics, ModelMap)> {
    let mut model = load_file(&o.urdf, &LoadOptions::default()).map_err(|e| ControlError::Model(e.to_string()))?;
    if let Some(params) = o.pads {
        for pad in model.bodies.iter_mut().flat_map(|b| b.pads.iter_mut()) {
            *pad = params.pad(pad.name.clone(), pad.center, pad.radius);
        }
    }
    let named = |e: ControlError| {
        ControlError::Model(format!("{}: {e} (the walker needs a sagittal11-like planar model, see urdf/README.md)", model.source))
    };
    let d = Dynamics::new(&model).map_err(|e| named(e.into()))?;
    let map = ModelMap::new(&model, &d).map_err(named)?;
    Ok((model, d, map))
}

/// Thigh and shank lengths (hip → knee → ankle joint origins) of the left leg.
pub fn leg_lengths(model: &Model, d: &Dynamics) -> Result<(f64, f64)> {
    let _ = model;
    let (k, a) = (d.body_index("shank_l")?, d.body_index("hindfoot_l")?);
    let q = d.neutral_configuration();
    let poses = d.forward_kinematics(&q)?;
    let hip = poses[d.body_index("thigh_l")?].translation.vector;
    let knee = poses[k].translation.vector;
    let ankle = poses[a].translation.vector;
    Ok(((knee - hip).norm(), (ankle - knee).norm()))
}

/// The start pose: knee flexed by `knee` (negative), ankle `ankle_back`
/// behind the hip so the COM stands over the middle of the foot, feet flat,
/// torso upright, the pads sunk to the static compression that carries the
/// body weight.
pub fn standing_start(model: &Model, d: &Dynamics, ankle_back: f64, knee: f64) -> Result<StartPose> {
    let mut start = StartPose::default();
    let flat = flat_foot_angle(model, d)?;
    let (l1, l2) = leg_lengths(model, d)?;
    let reach = (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * knee.cos()).sqrt();
    let dz = -(reach * reach - ankle_back * ankle_back).sqrt();
    let [h, k, a] = swing::leg_ik(-ankle_back, dz, 0.0, flat, l1, l2)
        .ok_or_else(|| ControlError::Model(format!("standing pose out of reach (knee {knee})")))?;
    for side in ["l", "r"] {
        start.joints.insert(format!("hip_{side}"), h);
        start.joints.insert(format!("knee_{side}"), k);
        start.joints.insert(format!("ankle_{side}"), a);
    }
    let mut q = d.neutral_configuration();
    for s in &d.layout().slots {
        if let Some(x) = start.joints.get(&s.name) {
            q[s.q_offset] = *x;
        }
    }
    let poses = d.forward_kinematics(&q)?;
    let lowest = crate::model::pads::lowest_pad_point(model, &poses)
        .ok_or_else(|| ControlError::Model(format!("{}: no pads to stand on", model.source)))?;
    // Sink the feet to the static pad compression that carries the body
    // weight (Eq. 4.1 at rest, f = k V, all four pads at one depth since the
    // feet are flat), so the controller starts from loaded feet.
    let weight = model.total_mass() * crate::sim::GRAVITY;
    let pads: Vec<(f64, f64)> = model.bodies.iter().flat_map(|b| b.pads.iter().map(|p| (p.stiffness, p.radius))).collect();
    let load = |depth: f64| -> f64 { pads.iter().map(|(k, r)| k * std::f64::consts::PI * depth * depth * (3.0 * r - depth) / 3.0).sum() };
    let (mut lo, mut hi) = (0.0, 0.02);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if load(mid) < weight { lo = mid } else { hi = mid }
    }
    start.joints.insert("base_z".into(), -lowest - lo);
    Ok(start)
}

/// Absolute foot angle (counter-clockwise, rad) at which the heel and forefoot
/// pads of the left foot touch a level ground together, with the midfoot at
/// rest. The heel pad of Table B.1 is larger than the forefoot pad, so this is
/// a toe-down angle of about 6.7°.
pub fn flat_foot_angle(model: &Model, d: &Dynamics) -> Result<f64> {
    let q = d.neutral_configuration();
    let poses = d.forward_kinematics(&q)?;
    let mut bottoms = Vec::new();
    for name in ["hindfoot_l", "forefoot_l"] {
        let b = d.body_index(name)?;
        for pad in &model.bodies[b].pads {
            let c = poses[b] * pad.center;
            bottoms.push((c.x, c.z - pad.radius));
        }
    }
    if bottoms.len() != 2 {
        return Err(ControlError::Model(format!("expected two pads on the left foot, found {}", bottoms.len())));
    }
    let (heel, fore) = if bottoms[0].0 < bottoms[1].0 { (bottoms[0], bottoms[1]) } else { (bottoms[1], bottoms[0]) };
    Ok(-(fore.1 - heel.1).atan2(fore.0 - heel.0))
}

/// Walking on a SLIP gait: the gait, where it started, the model geometry that maps the
/// SLIP onto the legs, and the current foot swing.
#[derive(Clone, Debug)]
struct GaitPlan {
    /// The gait of step 0 and of each step of a change after it; the last goes on.
    specs: Vec<GaitSpec>,
    gait: SlipGait,
    /// Gait time at simulated time zero.
    t0: f64,
    geometry: FootGeometry,
    legs: (f64, f64),
    swing: Option<(usize, FootSwing)>,
}

/// Where the SLIP's points sit on the model, measured on the flat-footed standing pose.
#[derive(Clone, Copy, Debug)]
struct FootGeometry {
    /// Hip joint relative to the HAT COM with the torso upright (x, z).
    hip_offset: [f64; 2],
    /// Ankle joint above the pad bottoms, flat foot.
    ankle_height: f64,
    /// Static pad compression when standing on both feet.
    depth: f64,
    /// The middle of a flat foot's two pad bottoms ahead of the ankle, and half the
    /// distance between them (m): where the double-stance sharing puts a foot's centre, and
    /// how far its COP can move from it.
    centre_ahead_of_ankle: f64,
    half_span: f64,
}

impl GaitPlan {
    /// The gait of step `n`.
    fn spec(&self, n: i64) -> &GaitSpec {
        &self.specs[(n.max(0) as usize).min(self.specs.len() - 1)]
    }

    /// The torso angle the walk holds (counter-clockwise, rad).
    fn theta0(&self) -> f64 {
        -self.specs[0].torso_lean
    }

    /// The swing foot's angle at its landing (counter-clockwise, rad): flat, pitched
    /// [`GaitSpec::landing_toe_down`] toe-down.
    fn landing_angle(&self, flat_angle: f64) -> f64 {
        flat_angle - self.specs[0].landing_toe_down
    }

    /// The hip joint with the HAT COM at `com` and the torso at [`GaitPlan::theta0`].
    fn hip(&self, com: [f64; 2]) -> [f64; 2] {
        let ([x, z], (s, c)) = (self.geometry.hip_offset, self.theta0().sin_cos());
        [com[0] + c * x - s * z, com[1] + s * x + c * z]
    }

    /// The swing leg's joint reference at `t`: inverse kinematics from the hip's
    /// reference (the SLIP mass carried to the hip, the torso at its set point) to the foot swing,
    /// differentiated by central differences over `h`. `None` if out of
    /// reach or not swinging.
    fn swing_reference(&self, t: f64, h: f64) -> Option<swing::JointReference> {
        let (_, fs) = self.swing?;
        let at = |tt: f64| {
            let hip = self.hip(self.gait.sample(tt + self.t0).com);
            let [x, z, angle] = fs.pose(tt);
            // A foot just out of reach (the trailing foot at lift-off, a few mm beyond
            // the reference hip's reach) is aimed at the nearest point the leg reaches.
            let (dx, dz) = (x - hip[0], z - hip[1]);
            let scale = (0.999 * (self.legs.0 + self.legs.1) / dx.hypot(dz)).min(1.0);
            swing::leg_ik(dx * scale, dz * scale, self.theta0(), angle, self.legs.0, self.legs.1)
        };
        let (a, b, c) = (at(t - h)?, at(t)?, at(t + h)?);
        Some(swing::JointReference {
            q: b,
            qd: [0, 1, 2].map(|j| (c[j] - a[j]) / (2.0 * h)),
            qdd: [0, 1, 2].map(|j| (c[j] - 2.0 * b[j] + a[j]) / (h * h)),
        })
    }
}

/// The swing foot aims its pads this far below the ground, so contact is made just
/// before the swing ends, at low speed (m).
const SWING_LANDING_DEPTH: f64 = 0.003;
/// Extra ankle height at mid-swing (m).
const SWING_CLEARANCE: f64 = 0.05;
/// Shortest swing planned (s).
const MIN_SWING_S: f64 = 0.15;

/// The part of a foot's half span its COP may use in a stop (the rest is margin).
const STOP_FOOT_MARGIN: f64 = 0.8;
/// Standing after a stop's shift, in [`WalkOptions::walk_and_stop`] (s).
const STANDING_AFTER_STOP_S: f64 = 1.0;
/// Standing still before a start from standing (s).
const STANDING_BEFORE_START_S: f64 = 0.5;
/// Where a start from standing holds its COP on the trailing foot, behind that foot's SLIP
/// foot point (m; the heel pad's bottom is about 0.1 m behind it): the first of these from
/// which the pendulum reaches the gait. Further back gathers more speed (0.75 m/s gaits
/// need 0.08 m) but puts the COP nearer the heel pad's edge: held at 0.06 m, 3 of 5
/// 0.6 m/s gaits started, walked and stopped standing after each of 3, 6 and 10 steps;
/// held at 0.08 m, 2 of 5.
const START_COP_BEHIND_FOOT_POINT: [f64; 3] = [0.06, 0.07, 0.08];

/// The start from standing into `gait` (SLIP step 0, model leg `gait.first` trailing): the
/// pendulum reference from rest to the SLIP at the trailing leg's lift-off, and the SLIP
/// there.
fn plan_start(gait: &SlipGait, params: StartParams) -> Result<(GaitStart, GaitSample)> {
    let end = gait.sample(gait.base.liftoff_s - 1e-9);
    let trail = end.foot[gait.first].ok_or_else(|| ControlError::Model("start: the trailing foot is not in stance at lift-off".into()))?;
    let state = MassState { pos: end.com, vel: end.vel, acc: end.acc };
    let mut planned = Err(ControlError::Model("start: no COP to hold".into()));
    for behind in START_COP_BEHIND_FOOT_POINT {
        planned = GaitStart::plan(state, trail - behind, params);
        if planned.is_ok() {
            break;
        }
    }
    Ok((planned?, end))
}

fn foot_geometry(model: &Model, d: &Dynamics, map: &ModelMap, start: &StartPose) -> Result<FootGeometry> {
    let mut q = d.neutral_configuration();
    for s in &d.layout().slots {
        if let Some(x) = start.joints.get(&s.name) {
            q[s.q_offset] = *x;
        }
    }
    let lm = &map.legs[0];
    let com = d.point_position(&q, map.hat, &map.hat_com)?;
    let hip = d.point_position(&q, lm.bodies[0], &Point3::origin())?;
    let ankle = d.point_position(&q, lm.hindfoot, &Point3::origin())?;
    let mut low = f64::INFINITY;
    let mut xs = Vec::new();
    for b in [lm.hindfoot, lm.forefoot] {
        for pad in &model.bodies[b].pads {
            let c = d.point_position(&q, b, &pad.center)?;
            low = low.min(c.z - pad.radius);
            xs.push(c.x);
        }
    }
    let (lo, hi) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    Ok(FootGeometry {
        hip_offset: [hip.x - com.x, hip.z - com.z],
        ankle_height: ankle.z - low,
        depth: -low,
        centre_ahead_of_ankle: 0.5 * (lo + hi) - ankle.x,
        half_span: 0.5 * (hi - lo),
    })
}

/// Hip, knee and ankle angles that put a leg's ankle at `ankle` with the hip at `hip`,
/// the torso at `torso` and the foot flat; `legs` is (thigh, shank).
fn flat_leg(legs: (f64, f64), flat_angle: f64, torso: f64, hip: [f64; 2], ankle: [f64; 2]) -> Option<[f64; 3]> {
    swing::leg_ik(ankle[0] - hip[0], ankle[1] - hip[1], torso, flat_angle, legs.0, legs.1)
}

/// The start pose's base: the torso at `torso` and its HAT COM at `com`. Returns the
/// configuration (legs at zero) and sets `base_*` in `start`.
fn place_torso(d: &Dynamics, map: &ModelMap, start: &mut StartPose, com: [f64; 2], torso: f64) -> Result<DVector<f64>> {
    let mut q = d.neutral_configuration();
    q[d.joint_slot("base_pitch")?.q_offset] = torso;
    let at = d.point_position(&q, map.hat, &map.hat_com)?;
    start.joints.insert("base_x".into(), com[0] - at.x);
    start.joints.insert("base_z".into(), com[1] - at.z);
    start.joints.insert("base_pitch".into(), torso);
    Ok(q)
}

/// The start of a walk at gait time `plan.t0`: the HAT COM at the SLIP mass with its
/// velocity, the torso still at its set point; a stance foot flat on its foot point, at
/// rest, its pads at their static compression; a swinging leg on the path from its last
/// foot point to its next one, with that path's joint rates. Returns the pose, the joint rates and
/// the swing under way.
fn walking_start(plan: &GaitPlan, d: &Dynamics, map: &ModelMap, flat_angle: f64) -> Result<WalkingStart> {
    let (gait, t0) = (&plan.gait, plan.t0);
    let g = gait.sample(t0);
    let geo = plan.geometry;
    let mut start = StartPose::default();
    let mut q = place_torso(d, map, &mut start, g.com, plan.theta0())?;
    let mut rates = vec![("base_x".to_string(), g.vel[0]), ("base_z".to_string(), g.vel[1])];
    // One foot carries the weight in single stance: about √2 the two-foot compression
    // (a sphere cap's volume grows as the depth squared).
    let stance_depth = if g.foot.iter().all(Option::is_some) { geo.depth } else { geo.depth * std::f64::consts::SQRT_2 };
    let mut swing = None;
    for k in 0..2 {
        let (now, rate) = match g.foot[k] {
            Some(foot) => {
                let ankle = [foot - plan.spec(0).foot_point, geo.ankle_height - stance_depth];
                let at = |dt: f64| {
                    let c = [g.com[0] + g.vel[0] * dt, g.com[1] + g.vel[1] * dt];
                    flat_leg(plan.legs, flat_angle, plan.theta0(), plan.hip(c), ankle).ok_or_else(|| {
                        ControlError::Model(format!("walking start: leg {k} cannot reach its foot point at x = {foot:.3} m"))
                    })
                };
                let (now, before, after) = (at(0.0)?, at(-1e-4)?, at(1e-4)?);
                (now, [0, 1, 2].map(|j| (after[j] - before[j]) / 2e-4))
            }
            None => {
                // Mid-swing: on the path from its last foot point to its next one.
                let (t_td, x_td) = gait.next_touchdown(t0, k);
                let mut t_lo = gait.next_liftoff(t0 - 2.0 * gait.period(), k);
                while gait.next_liftoff(t_lo, k) < t0 {
                    t_lo = gait.next_liftoff(t_lo, k);
                }
                let x_lo = x_td - 2.0 * gait.length();
                let fp = plan.spec(0).foot_point;
                let fs = FootSwing::new(
                    t_lo - t0,
                    t_td - t_lo,
                    [x_lo - fp, geo.ankle_height - geo.depth, flat_angle],
                    [x_td - plan.spec(1).foot_point, geo.ankle_height - SWING_LANDING_DEPTH, plan.landing_angle(flat_angle)],
                    SWING_CLEARANCE,
                );
                swing = Some((k, fs));
                let with = GaitPlan { swing, ..plan.clone() };
                let r = with
                    .swing_reference(0.0, 1e-4)
                    .ok_or_else(|| ControlError::Model(format!("walking start: swing leg {k} out of reach")))?;
                (r.q, r.qd)
            }
        };
        for j in 0..3 {
            let name = feedback::LEG_JOINTS[k][j];
            start.joints.insert(name.to_string(), now[j]);
            rates.push((name.to_string(), rate[j]));
        }
    }
    // Check that the pose puts the HAT COM where the gait is (the legs do not move it).
    for s in &d.layout().slots {
        if let Some(x) = start.joints.get(&s.name) {
            q[s.q_offset] = *x;
        }
    }
    let placed = d.point_position(&q, map.hat, &map.hat_com)?;
    if (placed.x - g.com[0]).abs() > 1e-9 || (placed.z - g.com[1]).abs() > 1e-9 {
        return Err(ControlError::Model(format!(
            "walking start: HAT COM placed at ({:.4}, {:.4}), gait at ({:.4}, {:.4})",
            placed.x, placed.z, g.com[0], g.com[1]
        )));
    }
    Ok(WalkingStart { pose: start, rates, swing })
}

/// A start from standing under way (see [`Walker`]'s `starting`).
#[derive(Clone, Debug)]
struct Starting {
    set_off: f64,
    reference: GaitStart,
    /// Centres of the trailing and leading feet (world x).
    centres: [f64; 2],
    lead: usize,
    /// The HAT COM height from rest to the SLIP's height, vertical speed and acceleration at
    /// the lift-off, over the start's last `START_HEIGHT_S`.
    height: swing::Quintic,
}

/// The last part of a start from standing in which the height joins the SLIP's (s).
const START_HEIGHT_S: f64 = 0.3;

impl Starting {
    /// Height, vertical speed and acceleration `t` s after setting off.
    fn height(&self, t: f64) -> (f64, f64, f64) {
        let d = START_HEIGHT_S.min(self.reference.duration());
        let r = (t - (self.reference.duration() - d)) / d;
        let (z, dz, ddz) = self.height.eval(r.clamp(0.0, 1.0));
        (z, dz / d, ddz / (d * d))
    }
}

/// The pose of a start from standing: both feet flat on their SLIP foot points of the
/// first double stance (`g`, the SLIP at the trailing leg's lift-off; pads at the two-foot
/// static compression), the HAT COM at rest at `(x0, height)`, the torso at its set
/// point. Returns the pose and the two feet's centres (trailing, leading).
fn standing_walk_start(
    plan: &GaitPlan,
    g: &GaitSample,
    d: &Dynamics,
    map: &ModelMap,
    flat_angle: f64,
    x0: f64,
    height: f64,
) -> Result<(StartPose, [f64; 2])> {
    let geo = plan.geometry;
    let trail = plan.gait.first;
    let mut start = StartPose::default();
    place_torso(d, map, &mut start, [x0, height], plan.theta0())?;
    let hip = plan.hip([x0, height]);
    let mut centres = [0.0; 2];
    for k in 0..2 {
        let foot = g.foot[k].ok_or_else(|| ControlError::Model(format!("start: leg {k} not in stance in the first double stance")))?;
        let ankle = [foot - plan.spec(0).foot_point, geo.ankle_height - geo.depth];
        let angles = flat_leg(plan.legs, flat_angle, plan.theta0(), hip, ankle).ok_or_else(|| {
            ControlError::Model(format!(
                "start from standing: leg {k} cannot reach its foot point at x = {foot:.3} m from the hip at ({:.3}, {:.3})",
                hip[0], hip[1]
            ))
        })?;
        for j in 0..3 {
            start.joints.insert(feedback::LEG_JOINTS[k][j].to_string(), angles[j]);
        }
        centres[if k == trail { 0 } else { 1 }] = ankle[0] + geo.centre_ahead_of_ankle;
    }
    Ok((start, centres))
}

/// Where and how a walk starts: the pose, the joint rates, and the swing under way.
struct WalkingStart {
    pose: StartPose,
    rates: Vec<(String, f64)>,
    swing: Option<(usize, FootSwing)>,
}

/// The SLIP gait a [`Scenario::Walk`] follows (an error for other scenarios).
pub fn walk_gait(o: &WalkOptions) -> Result<SlipGait> {
    let (_, _, map) = load_model(o)?;
    Ok(gait_of(o, &map)?.1)
}

/// The gaits of a walk's steps (step 0's first, then each of a change; the last goes on)
/// and the walk's SLIP gait.
fn gait_of(o: &WalkOptions, map: &ModelMap) -> Result<(Vec<GaitSpec>, SlipGait)> {
    let Scenario::Walk(spec) = o.scenario else {
        return Err(ControlError::Model("not a walking scenario".into()));
    };
    let (mut specs, mut gait) = match o.gait_change {
        None => (vec![spec], spec_gait(&spec, map)?),
        Some(change) => first_change(change, &spec, map)?,
    };
    let mut after = -1;
    for c in &o.planned_changes {
        if c.after_step <= after {
            return Err(ControlError::BadOption {
                name: "walk planned_changes after_step".into(),
                value: c.after_step as f64,
                expected: "steps from 0 on, each later than the change before",
            });
        }
        after = c.after_step;
        (gait, specs) = changed_after(&gait, &specs, c.after_step, &c.to, c.steps, map.hat_mass)?;
    }
    Ok((specs, gait))
}

/// A walk's first steps on another gait ([`GaitChange`]): the gaits of its steps and the
/// SLIP gait.
fn first_change(change: GaitChange, spec: &GaitSpec, map: &ModelMap) -> Result<(Vec<GaitSpec>, SlipGait)> {
    if !(1..=MAX_CHANGE_STEPS).contains(&change.steps) {
        return Err(ControlError::BadOption {
            name: "walk gait_change steps".into(),
            value: change.steps as f64,
            expected: CHANGE_STEPS_EXPECTED,
        });
    }
    let specs: Vec<GaitSpec> = (0..=change.steps as i64).map(|n| change.spec(spec, n)).collect();
    // One step's cycle at a time, each searched from the one before, so a missing cycle
    // is named by its step.
    let said = |n: usize, e: ControlError| {
        let g = &specs[n];
        ControlError::Model(format!(
            "change of gait: step {n} ({} m/s, rest length {} m, {} N/m, leg angle {} rad): {e}; another --change-steps puts the steps elsewhere",
            g.speed, g.rest_length, g.stiffness, g.leg_angle
        ))
    };
    let mut gait = spec_gait(&specs[0], map).map_err(|e| said(0, e))?;
    for (n, s) in specs.iter().enumerate().skip(1) {
        check_spec(s)?;
        gait = gait.changed_after(n as i64 - 1, &[(s.slip(map.hat_mass), s.speed)]).map_err(|e| said(n, e.into()))?;
    }
    Ok((specs, gait))
}

/// `gait` (with its steps' gaits `specs`) changed to `to` over `steps` steps after step
/// `kept`, from that step's gait, the steps' cycles searched together
/// ([`SlipGait::changed_after`]): the new SLIP gait and steps' gaits.
fn changed_after(
    gait: &SlipGait,
    specs: &[GaitSpec],
    kept: i64,
    to: &GaitSpec,
    steps: usize,
    hat_mass: f64,
) -> Result<(SlipGait, Vec<GaitSpec>)> {
    if !(1..=MAX_CHANGE_STEPS).contains(&steps) {
        return Err(ControlError::BadOption {
            name: "walk change of gait steps".into(),
            value: steps as f64,
            expected: CHANGE_STEPS_EXPECTED,
        });
    }
    check_spec(to)?;
    let last = *specs.last().expect("a walk has a gait");
    let change = GaitChange { from: specs.get(kept.max(0) as usize).copied().unwrap_or(last), steps };
    let new: Vec<GaitSpec> = (1..=steps as i64).map(|j| change.spec(to, j)).collect();
    let cycles: Vec<_> = new.iter().map(|g| (g.slip(hat_mass), g.speed)).collect();
    let gait =
        gait.clone().changed_after(kept, &cycles).map_err(|e| ControlError::Model(format!("change of gait after step {kept}: {e}")))?;
    let mut out = specs.to_vec();
    out.resize(kept.max(0) as usize + 1, last);
    out.extend(new);
    Ok((gait, out))
}

/// The SLIP gait of one spec, its options checked.
fn spec_gait(spec: &GaitSpec, map: &ModelMap) -> Result<SlipGait> {
    check_spec(spec)?;
    Ok(SlipGait::new(&spec.slip(map.hat_mass), spec.speed, 0, 0.0)?)
}

fn check_spec(spec: &GaitSpec) -> Result<()> {
    let sizes = [
        ("walk speed", spec.speed),
        ("walk rest_length", spec.rest_length),
        ("walk stiffness", spec.stiffness),
        ("walk leg_angle", spec.leg_angle),
    ];
    super::require_positive(&sizes, "a finite value above 0")?;
    // Angles that keep the foot a foot: a landing or a lean past 0.5 rad is not a gait.
    let angle = "a finite angle under 0.5 rad in magnitude";
    for (name, value, limit, expected) in [
        ("foot_point", spec.foot_point, f64::INFINITY, "a finite distance"),
        ("torso_lean", spec.torso_lean, 0.5, angle),
        ("landing_toe_down", spec.landing_toe_down, 0.5, angle),
    ] {
        if !(value.is_finite() && value.abs() < limit) {
            return Err(ControlError::BadOption { name: format!("walk {name}"), value, expected });
        }
    }
    let r = spec.roll_radius;
    if !(r.is_finite() && r >= 0.0 && r < 0.9 * spec.rest_length) {
        return Err(ControlError::BadOption { name: "walk roll_radius".into(), value: r, expected: "a radius from 0 to 0.9 rest lengths" });
    }
    Ok(())
}

/// Runs a scenario; see the module docs for what works.
pub fn run(o: &WalkOptions) -> Result<WalkSummary> {
    run_with(o, |_, _| {})
}

/// The walking controller of one sagittal model: the immutable model data (model, its
/// dynamics and index map, the options) and the controller's mutable state (phase
/// machine, swing plan, references, run statistics). The world it drives is passed to
/// each [`Walker::control`], so the same walker runs in [`run`] and in a Bevy system.
pub struct Walker {
    pub options: WalkOptions,
    model: Model,
    d: Dynamics,
    map: ModelMap,
    p0: Point3<f64>,
    flat_angle: f64,
    target: TorsoTarget,
    /// After a touchdown: (leading leg, time, COM x from, COM x to).
    landed: Option<(usize, f64, f64, f64)>,
    machine: PhaseMachine,
    swing_plan: Option<(usize, SwingTrajectory)>,
    last_qdd: Option<DVector<f64>>,
    last_cop: [Option<f64>; 2],
    /// The SLIP gait of [`Scenario::Walk`].
    plan: Option<GaitPlan>,
    /// A stop under way: the leading leg and the capture loop.
    stopping: Option<(usize, CaptureStop)>,
    /// Where the stopping step was aimed, once its swing is planned.
    stop_step: Option<StopStep>,
    /// A start from standing: when it sets off (s), the reference, the foot centres
    /// (trailing, leading) and the leading leg.
    starting: Option<Starting>,
    /// Control steps taken.
    step: usize,
    summary: WalkSummary,
    /// Commanded torques of the hips, knees and ankles.
    torques: RunTorques,
    /// Separate ground contacts per stance, from the feet's loads.
    contacts: ContactCounter,
    sq: f64,
    nsq: usize,
    fz_sum: f64,
    fz_n: usize,
}

/// The steps (the last ones) over which a walk's speed, step length and cadence are
/// measured.
pub const STEADY_STEPS: usize = 20;

/// The shortest control and physics step a walk takes (s).
pub const MIN_DT_S: f64 = 1e-4;
/// The longest (s): the pads' contact stiffness needs steps of a few milliseconds at
/// most, and the controller's gains (20 rad/s) are sampled at it.
pub const MAX_DT_S: f64 = 5e-3;

impl Walker {
    /// Loads the model, stands it on a half-space in a new world, and sets the controller
    /// up for `o.scenario`.
    pub fn new(o: &WalkOptions) -> Result<(Walker, World)> {
        // The pads need steps of a few milliseconds at most; below 0.1 ms a walk takes hours.
        crate::range::within("dt (s)", o.dt, MIN_DT_S, MAX_DT_S)?;
        // A day of walking: 10 km at 1.2 m/s is 8,333 s.
        crate::range::above("duration (s)", o.duration_s, 0.0, 86_400.0)?;
        let (model, d, map) = load_model(o)?;
        let flat_angle = flat_foot_angle(&model, &d)?;
        let mut start = standing_start(&model, &d, o.ankle_back, o.stance_knee)?;
        let mut rates = Vec::new();
        let mut machine = PhaseMachine::standing();
        let mut starting = None;
        let plan = match o.scenario {
            Scenario::Walk(_) => {
                let (specs, gait) = gait_of(o, &map)?;
                // Gait time 0 is mid single stance on leg `first` (the limit cycle's section).
                let mut plan = GaitPlan {
                    specs,
                    t0: 0.0,
                    gait,
                    geometry: foot_geometry(&model, &d, &map, &start)?,
                    legs: leg_lengths(&model, &d)?,
                    swing: None,
                };
                if let Some(params) = o.start_standing {
                    // From standing: the SLIP's first double stance, the body at rest over
                    // the start's x0; gait time reaches the trailing leg's lift-off as the
                    // start ends.
                    let (gs, end) = plan_start(&plan.gait, params)?;
                    let set_off = STANDING_BEFORE_START_S;
                    plan.t0 = plan.gait.base.liftoff_s - (set_off + gs.duration());
                    let (pose, centres) = standing_walk_start(&plan, &end, &d, &map, flat_angle, gs.x0, gs.height)?;
                    start = pose;
                    let lead = 1 - plan.gait.first;
                    machine.phase = Phase::Double { leading: Some(lead) };
                    let height =
                        swing::Quintic::new(gs.height, 0.0, 0.0, end.com[1], end.vel[1], end.acc[1], START_HEIGHT_S.min(gs.duration()));
                    starting = Some(Starting { set_off, reference: gs, centres, lead, height });
                } else {
                    let w = walking_start(&plan, &d, &map, flat_angle)?;
                    (start, rates, plan.swing) = (w.pose, w.rates, w.swing);
                    machine.phase = match plan.swing {
                        Some((k, _)) => Phase::Single { stance: 1 - k },
                        None => Phase::Double { leading: Some(1 - plan.gait.first) },
                    };
                }
                Some(plan)
            }
            _ => None,
        };
        let mut world = World::new(o.dt)?;
        world.stiction = o.stiction;
        world.rigid_pad_contact = o.rigid_contact;
        world.add_ground(GroundKind::HalfSpace);
        let robot = crate::sim::dim2::spawn_model(&mut world, &model, &start)?;
        if !rates.is_empty() {
            world.set_robot_joint_rates(robot, &rates)?;
        }
        let weight = model.total_mass() * crate::sim::GRAVITY;
        let (q0, _) = read_state(&world, &d)?;
        let p0 = d.point_position(&q0, map.hat, &map.hat_com)?;
        let summary = WalkSummary {
            steps_completed: 0,
            fell: false,
            stop_reason: None,
            double_stance_phases: 1,
            single_stance_s: 0.0,
            max_com_tracking_error_m: 0.0,
            max_com_tracking_error_by_step_m: vec![0.0],
            touchdowns: Vec::new(),
            rms_com_tracking_error_m: 0.0,
            mean_speed_mps: None,
            step_length_m: None,
            cadence_steps_per_min: None,
            contacts_per_stance: 0,
            max_torso_error_rad: 0.0,
            peak_joint_torque_nm: map.actuated.iter().map(|j| (j.clone(), 0.0)).collect(),
            joint_torques: BTreeMap::new(),
            joint_torques_by_phase: BTreeMap::new(),
            max_saturation_nm: 0.0,
            realtime_factor: 0.0,
            engine_realtime_factor: 0.0,
            body_weight_n: weight,
            simulated_s: 0.0,
            final_mean_vertical_force_n: 0.0,
            max_pad_compression_m: BTreeMap::new(),
            slip_gait: plan.as_ref().map(|p| GaitInfo::of(p.gait.last())),
            stop: None,
            samples: Vec::new(),
        };
        let walker = Walker {
            options: o.clone(),
            target: TorsoTarget {
                com: [p0.x, p0.z],
                com_vel: [0.0; 2],
                com_acc: [0.0; 2],
                theta0: plan.as_ref().map_or(0.0, GaitPlan::theta0),
            },
            model,
            d,
            map,
            p0,
            flat_angle,
            landed: None,
            machine,
            plan,
            stopping: None,
            stop_step: None,
            starting,
            swing_plan: None,
            last_qdd: None,
            last_cop: [None, None],
            step: 0,
            summary,
            torques: Default::default(),
            contacts: ContactCounter::default(),
            sq: 0.0,
            nsq: 0,
            fz_sum: 0.0,
            fz_n: 0,
        };
        Ok((walker, world))
    }

    /// The model this walker controls.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Names of the six actuated joints, in the order of [`WalkSample::tau`].
    pub fn actuated(&self) -> &[String; 6] {
        &self.map.actuated
    }

    /// Whether the run has stopped (fall or controller failure): `control` then does nothing.
    pub fn stopped(&self) -> bool {
        self.summary.fell || self.summary.stop_reason.is_some()
    }

    /// Changes the walk's gait to `to` over `steps` (1 to [`MAX_CHANGE_STEPS`]) steps, each
    /// on its own SLIP limit cycle as in a [`GaitChange`], from the first step not yet
    /// committed: the step under way and the one a planned swing lands in keep their
    /// timing and foot points. `to`'s torso
    /// lean and landing are not used (the walk's are kept). Refused, the walk unchanged,
    /// when not walking on the SLIP or stopping, with `steps` out of range, or when a step's
    /// SLIP has no walking cycle.
    pub fn change_gait(&mut self, to: GaitSpec, steps: usize) -> Result<()> {
        if self.stopping.is_some() || self.stopped() {
            return Err(ControlError::Model("change of gait: the walk is stopping or has stopped".into()));
        }
        let Some(plan) = self.plan.as_mut() else {
            return Err(ControlError::Model("change of gait: not walking on the SLIP".into()));
        };
        let now = self.step as f64 * self.options.dt + plan.t0;
        let landing = plan.swing.map(|(_, f)| plan.gait.step_at(f.t_start + f.duration + plan.t0 - 1e-6));
        let kept = plan.gait.step_at(now).max(landing.unwrap_or(0)).max(0);
        (plan.gait, plan.specs) = changed_after(&plan.gait, &plan.specs, kept, &to, steps, self.map.hat_mass)?;
        self.summary.slip_gait = Some(GaitInfo::of(plan.gait.last()));
        Ok(())
    }

    /// One control step: contact and spring passes, sensing, the phase machine, the
    /// control model solve (Eqs. 5.44–5.70) and the joint torques applied to `world`,
    /// which the caller then advances ([`World::advance`]). `None` once the model has
    /// fallen or the controller failed ([`WalkSummary::stop_reason`] says which).
    pub fn control(&mut self, world: &mut World) -> Result<Option<WalkSample>> {
        if self.stopped() {
            return Ok(None);
        }
        let Walker {
            options: o,
            model,
            d,
            map,
            p0,
            flat_angle,
            target,
            landed,
            machine,
            swing_plan,
            last_qdd,
            last_cop,
            plan,
            stopping,
            stop_step,
            starting,
            step,
            summary: s,
            torques,
            contacts,
            sq,
            nsq,
            fz_sum,
            fz_n,
        } = self;
        let (model, d, map, p0) = (&*model, &*d, &*map, *p0);
        let t = *step as f64 * o.dt;
        world.contact_pass();
        world.spring_pass();
        let (q, v) = read_state(world, d)?;
        let fl = foot_loads(world);
        let (loads, cop) = (fl.load, fl.cop);
        contacts.update(t, loads);
        // Foot model: flat (pinned at both pads) only while both its heel and
        // forefoot carry load; a foot with one pad loaded is the rigid foot
        // pinned at its COP (Fig. 5.8E). Pinning an unloaded pad lets the model
        // pull on the ground: a foot being unloaded keeps a ground couple that
        // the zero-force share cannot remove (its forefoot carried 15–56 N to
        // the end of the ramp, then a hip-torque step at release), and a stance
        // foot rolled onto its forefoot is modelled as still flat.
        let flat = [0, 1].map(|k| fl.pads[k].iter().all(|&f| f > PAD_LOADED_N));
        // Planned shares of the double-stance load (Eqs. 5.65–5.67 weights):
        // equal in quiet standing. (Measured loads as weights feed back on
        // themselves: the more loaded leg is told to push harder.)
        let mut share = [1.0, 1.0];
        // One kinematic pass at the measured state serves the torso state and the velocity
        // projection (which reads only its poses), one mass matrix the projection and solve.
        let kin = d.kinematics(&q, Some(&v))?;
        let mass = kin.mass_matrix();
        let (pos, vel) = feedback::torso_state_of(&kin, map)?;

        // Fall detection: HAT COM height or torso angle out of range.
        if pos[1] < 0.9 || pos[2].abs() > 0.6 {
            s.fell = true;
            s.stop_reason = Some(format!("fell at t = {t:.3} s (HAT COM z = {:.3} m, torso {:.3} rad)", pos[1], pos[2]));
            return Ok(None);
        }

        // Scenario: unloading ramp and release.
        let mut scale = [1.0, 1.0];
        let mut sharing = Sharing::HipWrench;
        let mut release = None;
        if let Some((leg, release_s, unload_s, _)) = o.scenario.lift()
            && t >= release_s
            && matches!(machine.phase, Phase::Double { .. })
            && swing_plan.is_none()
            && landed.is_none()
        {
            let r = ((t - release_s) / unload_s).clamp(0.0, 1.0);
            // Minimum-jerk ramp of the leg's ground-force share, 1 → 0.
            scale[leg] = 1.0 - min_jerk(r).0;
            sharing = Sharing::GroundForce;
            if r >= 1.0 {
                release = Some(leg);
            }
        }
        // After touchdown: the leading leg's ground-force share ramps 0 → 1
        // (continuous with swing, where it carried nothing) while the COM
        // reference moves to the middle of the new base of support; the feet
        // share the ground moments too (`Sharing::GroundWrench`), so neither
        // foot is driven onto its toe or heel while the other has room.
        if let (Some((lead, t_td, x0, x1)), Scenario::Step { shift_s, .. }) = (*landed, o.scenario) {
            let r = (t - t_td) / shift_s;
            let (b, db, ddb) = min_jerk(r);
            if r < 1.0 {
                scale[lead] = b;
            }
            sharing = Sharing::GroundWrench;
            target.com[0] = x0 + (x1 - x0) * b;
            target.com_vel[0] = if r < 1.0 { (x1 - x0) * db / shift_s } else { 0.0 };
            target.com_acc[0] = if r < 1.0 { (x1 - x0) * ddb / (shift_s * shift_s) } else { 0.0 };
        }
        // Walking on the SLIP: the reference COM (with its velocity and acceleration,
        // Eqs. 5.44–5.45), the double-stance shares (each leg's SLIP vertical force,
        // which starts from zero at the SLIP's touchdown and returns to zero at its
        // lift-off, so the load hand-over is continuous) and the release of the trailing
        // leg when the SLIP lifts it.
        if let Some(p) = plan.as_ref() {
            let g = p.gait.sample(t + p.t0);
            target.com = g.com;
            target.com_vel = g.vel;
            target.com_acc = g.acc;
            share = g.load.map(|f| f.max(0.0));
            sharing = match o.double_stance_forces {
                DoubleStanceForces::Parallel => Sharing::GroundWrench,
                // Each SLIP leg's slope, foot point (on the ground) to mass; a leg the
                // SLIP has in the air has no load share, so its slope does not matter.
                DoubleStanceForces::SlipLegs => Sharing::SlipLegs { slope: g.cop.map(|f| f.map_or(0.0, |x| (g.com[0] - x) / g.com[1])) },
            };
            if let Phase::Double { leading } = machine.phase {
                release = (0..2).find(|&k| g.foot[k].is_none() && Some(k) != leading);
            }
        }
        // Starting from standing: the pendulum reference from rest to the SLIP's lift-off
        // state, the shares the lever rule of its COP between the feet; no leg is released
        // until the SLIP lifts the trailing one.
        if let Some(st) = starting.as_ref().filter(|st| t < st.set_off + st.reference.duration()) {
            let (x, xd, xdd, cop) = st.reference.sample(t - st.set_off);
            let (z, zd, zdd) = st.height(t - st.set_off);
            target.com = [x, z];
            target.com_vel = [xd, zd];
            target.com_acc = [xdd, zdd];
            let [c_trail, c_lead] = st.centres;
            let w = ((cop - c_trail) / (c_lead - c_trail)).clamp(0.0, 1.0);
            share[st.lead] = w;
            share[1 - st.lead] = 1.0 - w;
            release = None;
            // The pendulum's shares, not the SLIP legs': parallel forces.
            sharing = Sharing::GroundWrench;
        }
        // Stopping: the capture-point loop sets the horizontal acceleration (its own
        // feedback, so no COM error term) and the shares, the height is held, and no leg is
        // released.
        let mut capture = None;
        if let Some((lead, cs)) = stopping.as_mut() {
            let c = cs.command(t, pos[0], vel[0], o.dt);
            target.com = [pos[0], cs.height];
            target.com_vel = [vel[0], 0.0];
            target.com_acc = [c.acc_x, 0.0];
            share[*lead] = c.lead_share;
            share[1 - *lead] = 1.0 - c.lead_share;
            release = None;
            // The capture loop's shares, not the SLIP legs': parallel forces.
            sharing = Sharing::GroundWrench;
            capture = Some(c);
        }
        let swing_phase =
            swing_plan.map(|(_, p)| p.phase(t)).or_else(|| plan.as_ref().and_then(|p| p.swing).map(|(_, f)| f.phase(t))).unwrap_or(0.0);
        match machine.update(loads, swing_phase, release) {
            Transition::LiftOff(leg) => {
                let lm = &map.legs[leg];
                let qj = [0, 1, 2].map(|j| q[lm.q[j]]);
                let vj = [0, 1, 2].map(|j| v[lm.v[j]]);
                let aj = last_qdd.as_ref().map(|a| [0, 1, 2].map(|j| a[lm.v[j]])).unwrap_or([0.0; 3]);
                match o.scenario {
                    Scenario::OneLeg { swing_s, lift_hip, lift_knee, .. } => {
                        let goal = [lift_hip, lift_knee, -(lift_hip + lift_knee)];
                        *swing_plan = Some((leg, SwingTrajectory::plan(t, swing_s, qj, vj, aj, goal, [0.0; 3])));
                    }
                    Scenario::Step { swing_s, step_length, .. } => {
                        let goal = heel_strike_posture(model, d, map, &q, leg, step_length)?;
                        // Clearance: extra hip and knee flexion mid-swing.
                        *swing_plan = Some((leg, SwingTrajectory::plan(t, swing_s, qj, vj, aj, goal, [0.35, -0.8, 0.25])));
                    }
                    Scenario::Walk(_) => {
                        let p = plan.as_mut().expect("a walk has a gait plan");
                        let tg = t + p.t0;
                        let (t_td, foot) = p.gait.next_touchdown(tg, leg);
                        let ankle = d.point_position(&q, map.legs[leg].hindfoot, &Point3::origin())?;
                        let angle = -d.body_pose(&q, map.legs[leg].hindfoot)?.rotation.scaled_axis().y;
                        // The landing foot is the next step's stance foot: that step's foot point.
                        let mut land = foot - p.spec(p.gait.step_at(t_td) + 1).foot_point;
                        if let Some(ws) = o.stop.filter(|ws| s.steps_completed + 1 == ws.step) {
                            // The stopping step puts its foot's centre at the FPE (or the capture
                            // point) of the SLIP's touchdown state, each evaluated for the
                            // hand-over.
                            let g = p.gait.sample(t_td);
                            let at_touchdown = MassState { pos: g.com, vel: g.vel, acc: g.acc };
                            let capture = stop::handover_capture(at_touchdown, ws.params.handover_s, ws.params.gravity)?;
                            let fpe = match ws.params.placement {
                                StopPlacement::Fpe => stop::fpe_after_handover(
                                    at_touchdown,
                                    ws.params.handover_s,
                                    map.hat_mass,
                                    model.bodies[map.hat].inertia.inertia_com[(1, 1)],
                                    ws.params.gravity,
                                )?,
                                StopPlacement::CapturePoint => None,
                            };
                            *stop_step = Some(StopStep {
                                fpe_ahead_of_com_m: fpe.map(|x| x - g.com[0]),
                                capture_ahead_of_com_m: capture - g.com[0],
                            });
                            land = fpe.unwrap_or(capture) - p.geometry.centre_ahead_of_ankle;
                        }
                        let to = [land, p.geometry.ankle_height - SWING_LANDING_DEPTH, p.landing_angle(*flat_angle)];
                        p.swing =
                            Some((leg, FootSwing::new(t, (t_td - tg).max(MIN_SWING_S), [ankle.x, ankle.z, angle], to, SWING_CLEARANCE)));
                    }
                    Scenario::Stand => {}
                }
            }
            Transition::Touchdown(lead) => {
                s.double_stance_phases += 1;
                s.steps_completed += 1;
                s.max_com_tracking_error_by_step_m.push(0.0);
                s.touchdowns.push(TouchdownAt { time_s: t, hat_com_x_m: pos[0] });
                *swing_plan = None;
                if let Some(p) = plan.as_mut() {
                    p.swing = None;
                    if let Some(ws) = o.stop.filter(|ws| s.steps_completed == ws.step) {
                        // The stop starts: the capture loop on the two feet as they landed.
                        let (lead_centre, trail_centre) = (foot_mid_x(d, map, model, &q, lead), foot_mid_x(d, map, model, &q, 1 - lead));
                        let g = p.gait.sample(t + p.t0);
                        let now = MassState { pos: [pos[0], pos[1]], vel: [vel[0], vel[1]], acc: g.acc };
                        let rest = stop::handover_capture(now, ws.params.handover_s, ws.params.gravity)?;
                        let cs = CaptureStop::new(
                            ws.params,
                            trail_centre,
                            lead_centre,
                            STOP_FOOT_MARGIN * p.geometry.half_span,
                            g.com[1],
                            t,
                            rest,
                        )?;
                        s.stop = Some(StopSummary {
                            touchdown_s: t,
                            step_length_m: lead_centre - trail_centre,
                            capture_point_ahead_of_lead_centre_m: stop::capture_point(pos[0], vel[0], cs.omega()) - lead_centre,
                            final_com_speed_mps: vel[0].hypot(vel[1]),
                            final_com_from_feet_middle_m: pos[0] - 0.5 * (lead_centre + trail_centre),
                            final_loads_n: loads,
                            aimed: stop_step.unwrap_or(StopStep { fpe_ahead_of_com_m: None, capture_ahead_of_com_m: rest - pos[0] }),
                            standing: false,
                        });
                        *stopping = Some((lead, cs));
                    }
                } else {
                    // COM reference: to the middle of the two ankles.
                    let ankle = |k: usize| d.point_position(&q, map.legs[k].hindfoot, &Point3::origin()).map(|p| p.x);
                    let mid = 0.5 * (ankle(0)? + ankle(1)?) + (p0.x - ankle(1 - lead)?);
                    *landed = Some((lead, t, target.com[0], mid));
                }
            }
            Transition::None => {}
        }

        // In double stance after a touchdown, a foot that is not flat (the
        // landing foot on its heel, or either foot rocked onto a pad) is turned
        // back to flat under control: a foot on one pin turns freely in the
        // control model, an uncontrolled mode that let the landed foot tip
        // toe-up about its heel and the trailing foot roll over its toe. One
        // foot at a time (its row replaces the moment share), the leading
        // foot first (the step's landed leg, or a walk's leading leg).
        let lead = match (machine.phase, *landed) {
            (Phase::Double { .. }, Some((lead, ..))) => Some(lead),
            (Phase::Double { leading }, None) if plan.is_some() => leading,
            _ => None,
        };
        let rolling = lead.and_then(|lead| [lead, 1 - lead].into_iter().find(|&k| !flat[k]));

        // Leg tasks.
        let mut legs = [LegTask::Stance { cop: [0.0; 2], load: 0.0, flat: false }; 2];
        for k in 0..2 {
            let swinging = matches!(machine.phase, Phase::Single { stance } if stance != k);
            legs[k] = if rolling == Some(k) {
                // Heel or toe rocker: pinned at the COP, the foot turned to flat
                // by a critically damped PD on its angle (ω = 20 rad/s).
                let hf = map.legs[k].hindfoot;
                let phi = -kin.body_pose(hf)?.rotation.scaled_axis().y;
                let rate = -kin.frame_velocity(hf, &Point3::origin())?[4];
                let x = cop[k].or(last_cop[k]).unwrap_or_else(|| foot_mid_x(d, map, model, &q, k));
                last_cop[k] = Some(x);
                let foot_acc = -400.0 * (phi - *flat_angle) - 40.0 * rate;
                LegTask::Rolling { cop: [x, 0.0], load: share[k] * scale[k], foot_acc }
            } else if swinging {
                let lm = &map.legs[k];
                let qj = [0, 1, 2].map(|j| q[lm.q[j]]);
                let vj = [0, 1, 2].map(|j| v[lm.v[j]]);
                let reference = match plan.as_ref() {
                    Some(p) => match p.swing_reference(t, o.dt) {
                        Some(r) => r,
                        None => {
                            s.stop_reason = Some(format!("swing of leg {k} out of reach at t = {t:.3} s"));
                            return Ok(None);
                        }
                    },
                    None => swing_plan.expect("a swinging leg has a plan").1.sample(t),
                };
                LegTask::Swing { qdd: swing::computed_torque_acceleration(&o.gains, &reference, &qj, &vj) }
            } else {
                let x = match cop[k] {
                    Some(x) => x,
                    None => last_cop[k].unwrap_or_else(|| foot_mid_x(d, map, model, &q, k)),
                };
                last_cop[k] = Some(x);
                LegTask::Stance { cop: [x, 0.0], load: share[k] * scale[k], flat: flat[k] }
            };
        }
        if let Phase::Single { .. } = machine.phase {
            s.single_stance_s += o.dt;
        }

        let acc = feedback::commanded_torso_acceleration(&o.gains, target, &pos, &vel);
        let vc = feedback::project_velocity_of(&kin, &mass, map, &v, &legs)?;
        let solved =
            kin.with_velocity(&vc).map_err(ControlError::from).and_then(|k| feedback::solve_with_mass(&k, &mass, map, acc, &legs, sharing));
        let sol = match solved {
            Ok(sol) => sol,
            Err(e) => {
                s.stop_reason = Some(format!("controller failed at t = {t:.3} s: {e}"));
                return Ok(None);
            }
        };
        *last_qdd = Some(sol.qdd.clone());
        let mut tau = sol.tau;
        // Rapier's rigid contact has no pad modes to damp (there the damping only fights
        // the solver's own corrections: 42 of 73 gaits walked with it, 55 without).
        if o.gains.contact_damping != [0.0; 3] && !o.rigid_contact {
            let damping = feedback::contact_mode_damping(map, &v, &vc, o.gains.contact_damping);
            for k in 0..2 {
                for j in 0..3 {
                    tau[k][j] += damping[k][j];
                }
            }
        }
        // A walk's double stances before its start sets off and from its stop's touchdown
        // on are standing, not steps.
        let standing =
            matches!(machine.phase, Phase::Double { .. }) && (starting.as_ref().is_some_and(|st| t < st.set_off) || stopping.is_some());
        for k in 0..2 {
            let phase = if standing { LegPhase::Standing } else { LegPhase::of(machine.phase, k) };
            for j in 0..3 {
                let name = &map.actuated[3 * k + j];
                let applied = world.apply_joint_torque(name, tau[k][j])?;
                torques.add(phase, j, tau[k][j], applied);
                s.max_saturation_nm = s.max_saturation_nm.max((applied - tau[k][j]).abs());
                let peak = s.peak_joint_torque_nm.get_mut(name).expect("joint");
                *peak = peak.max(applied.abs());
            }
        }
        let err = ((pos[0] - target.com[0]).powi(2) + (pos[1] - target.com[1]).powi(2)).sqrt();
        s.max_com_tracking_error_m = s.max_com_tracking_error_m.max(err);
        if let Some(step) = s.max_com_tracking_error_by_step_m.last_mut() {
            *step = step.max(err);
        }
        s.max_torso_error_rad = s.max_torso_error_rad.max((pos[2] - target.theta0).abs());
        *sq += err * err;
        *nsq += 1;
        if t >= o.duration_s - 0.5 {
            *fz_sum += loads[0] + loads[1];
            *fz_n += 1;
        }
        for (pad, f) in world.pads.iter().chain(&world.rigid_pads).zip(world.pad_forces()) {
            // (The name is cloned only the first time: this runs every control step.)
            match s.max_pad_compression_m.get_mut(&pad.name) {
                Some(deepest) => *deepest = deepest.max(f.depth),
                None => {
                    s.max_pad_compression_m.insert(pad.name.clone(), f.depth.max(0.0));
                }
            }
        }
        let weight = s.body_weight_n;
        if let (Some((_, cs)), Some(st)) = (stopping.as_ref(), s.stop.as_mut()) {
            st.final_com_speed_mps = vel[0].hypot(vel[1]);
            st.final_com_from_feet_middle_m = pos[0] - 0.5 * (cs.lead_centre + cs.trail_centre);
            st.final_loads_n = loads;
            st.standing = st.final_com_speed_mps < 0.01 && loads.iter().all(|&f| f > 0.25 * weight && f < 0.75 * weight);
        }
        let sample = WalkSample {
            t,
            com: [pos[0], pos[1]],
            com_ref: target.com,
            torso: pos[2],
            torso_ref: target.theta0,
            loads,
            horizontal: fl.horizontal,
            pads: fl.pads,
            tau,
            joints: [0, 1].map(|k| [0, 1, 2].map(|j| q[map.legs[k].q[j]])),
            cop,
            phase: machine.phase,
            capture,
        };
        if o.sample_every > 0 && *step % o.sample_every == 0 {
            s.samples.push(sample.clone());
        }
        Ok(Some(sample))
    }

    /// Call after the world has advanced past a [`Walker::control`] step.
    pub fn advanced(&mut self) {
        self.step += 1;
    }

    /// The run's summary so far; `realtime_factor` is left for the caller, who knows the
    /// wall time.
    pub fn summary(&self) -> WalkSummary {
        let mut s = self.summary.clone();
        s.simulated_s = self.step as f64 * self.options.dt;
        s.rms_com_tracking_error_m = if self.nsq > 0 { (self.sq / self.nsq as f64).sqrt() } else { 0.0 };
        s.final_mean_vertical_force_n = if self.fz_n > 0 { self.fz_sum / self.fz_n as f64 } else { 0.0 };
        let body_mass = s.body_weight_n / crate::sim::GRAVITY;
        s.joint_torques = self.torques.stats(body_mass);
        s.joint_torques_by_phase = self.torques.stats_by_phase(body_mass);
        let td: Vec<(f64, f64)> = s.touchdowns.iter().map(|t| (t.time_s, t.hat_com_x_m)).collect();
        let steady = gait_metrics::last_steps(&td, STEADY_STEPS);
        s.mean_speed_mps = steady.map(|m| m.mean_speed_mps);
        s.step_length_m = steady.map(|m| m.step_length_m);
        s.cadence_steps_per_min = steady.map(|m| m.cadence_steps_per_min);
        s.contacts_per_stance = self.contacts.max_per_stance();
        s
    }
}

/// [`run`] with `observe` called every control step, after the controller and before
/// the world advances, with the world (its pad forces from this step's contact pass)
/// and that step's sample: the hook for recording and GRF files.
pub fn run_with(o: &WalkOptions, mut observe: impl FnMut(&World, &WalkSample)) -> Result<WalkSummary> {
    let (mut walker, mut world) = Walker::new(o)?;
    let n = (o.duration_s / o.dt).round() as usize;
    let wall = Instant::now();
    let mut engine = std::time::Duration::ZERO;
    for _ in 0..n {
        let Some(sample) = walker.control(&mut world)? else { break };
        observe(&world, &sample);
        let t = Instant::now();
        world.advance()?;
        engine += t.elapsed();
        walker.advanced();
    }
    let mut s = walker.summary();
    s.realtime_factor = s.simulated_s / wall.elapsed().as_secs_f64().max(1e-9);
    s.engine_realtime_factor = s.simulated_s / engine.as_secs_f64().max(1e-9);
    Ok(s)
}

/// Hip, knee and ankle angles of leg `leg` at heel strike: ankle `step` ahead
/// of the other (stance) leg's ankle, foot turned 0.15 rad toe-up from flat,
/// heel pad bottom 3 mm below the ground (so contact is made just before the
/// swing ends, at low speed), with the torso and hip where they are now.
fn heel_strike_posture(model: &Model, d: &Dynamics, map: &ModelMap, q: &DVector<f64>, leg: usize, step: f64) -> Result<[f64; 3]> {
    let (l1, l2) = leg_lengths(model, d)?;
    let lm = &map.legs[leg];
    let hip = d.point_position(q, lm.bodies[0], &Point3::origin())?;
    let stance_ankle = d.point_position(q, map.legs[1 - leg].hindfoot, &Point3::origin())?;
    let torso = -d.body_pose(q, map.hat)?.rotation.scaled_axis().y;
    let foot = flat_foot_angle(model, d)? + HEEL_STRIKE_TOE_UP;
    let (c, r) = lm.heel_pad;
    let dx = stance_ankle.x + step - hip.x;
    let mut dz = stance_ankle.z - hip.z;
    let mut goal = [0.0; 3];
    for _ in 0..3 {
        goal = swing::leg_ik(dx, dz, torso, foot, l1, l2).ok_or_else(|| ControlError::Model(format!("step {step} m out of reach")))?;
        let mut qt = q.clone();
        for j in 0..3 {
            qt[lm.q[j]] = goal[j];
        }
        let bottom = d.point_position(&qt, lm.hindfoot, &c)?.z - r;
        dz -= bottom + 0.003;
    }
    Ok(goal)
}

/// World x of the midpoint of a foot's two pad centres (the COP fallback for
/// an unloaded stance foot).
fn foot_mid_x(d: &Dynamics, map: &ModelMap, model: &Model, q: &DVector<f64>, k: usize) -> f64 {
    let lm = &map.legs[k];
    let mut xs = Vec::new();
    for b in [lm.hindfoot, lm.forefoot] {
        for pad in &model.bodies[b].pads {
            if let Ok(p) = d.point_position(q, b, &pad.center) {
                xs.push(p.x);
            }
        }
    }
    if xs.is_empty() {
        d.point_position(q, lm.hindfoot, &Point3::origin()).map(|p| p.x).unwrap_or(0.0)
    } else {
        xs.iter().sum::<f64>() / xs.len() as f64
    }
}
