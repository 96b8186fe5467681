"""Field layouts shared by all contact kernels: contact rows, regions, strips, model codes.

This module is plain Python constants (no numba, no numpy): the MCAP writer
and reader import it without pulling in the engine.

Contact rows

The contact search fills ``out[side, slot, field]`` (``side`` 0 = left,
1 = right; up to :data:`MAXC` contacts per wheel); normal and tangential
models add their results in the same row, so the numbers the dynamics used
are the ones the output step logs. All vectors are in the TRACK frame at the
wheelset's station (:mod:`railsim.frames`); all values SI.
"""

MAXC = 3  #: contacts per wheel

ACTIVE = 0  #: 1.0 when the contact penetrates (delta > 0), else 0.0
Y_W = 1  #: contact position on the wheel profile, y_w [m] (from the tape circle, + field side)
Y_R = 2  #: contact position on the rail profile, y_r [m] (rail profile frame, + field side)
S_W = 3  #: wheel profile arc length at the contact [m]
S_R = 4  #: rail profile arc length at the contact [m]
X = 5  #: contact point, track frame x [m] (lead ahead of the axle from yaw)
Y = 6  #: contact point, track frame y [m]
Z = 7  #: contact point, track frame z [m] (on the rail surface)
GAMMA = 8  #: contact angle [rad], positive when the normal tilts to the track centre
R_ROLL = 9  #: rolling radius: distance of the wheel contact point from the axle [m]
KWX = 10  #: wheel principal curvature in the rolling direction [1/m] (cos(gamma_w)/r)
KWY = 11  #: wheel lateral (profile) curvature [1/m], positive convex towards the rail
KRX = 12  #: rail longitudinal curvature [1/m] (0: straight prism)
KRY = 13  #: rail lateral (profile) curvature [1/m], positive convex towards the wheel
GAP = 14  #: normal gap [m] (negative = interpenetration)
DELTA = 15  #: normal penetration (approach) max(-GAP, 0) [m]
NX, NY, NZ = 16, 17, 18  #: contact normal n, rail -> wheel
T1X, T1Y, T1Z = 19, 20, 21  #: rolling direction t1
T2X, T2Y, T2Z = 22, 23, 24  #: lateral direction t2 = n x t1
RX, RY, RZ = 25, 26, 27  #: wheel contact point relative to the wheelset centre [m]
GAP_V = 28  #: vertical gap [m]
# filled by the normal and tangential models
FN = 29  #: normal force magnitude [N]
A = 30  #: semi-axis in rolling direction [m]
B = 31  #: semi-axis lateral [m]
PMAX = 32  #: maximum pressure [Pa]
XI, ETA, PHI = 33, 34, 35  #: creepages [-], [-], [1/m]
FX, FY, MZ = 36, 37, 38  #: creep forces on the wheel in the contact frame [N], spin moment [N m]
NSTRIP = 39  #: number of patch strips of this contact in the strip array (0: elliptic patch)
# shape of a strip patch as a double-elliptic region (two half-ellipses sharing the rolling
# semi-axis AMAX, lateral semi-axes B1 and B2 on either side of the longest strip): the shape
# data of the lookup-table creep of seed 000 / KBTNH; zero for elliptic patches
AMAX = 40  #: largest strip half-length [m]
B1 = 41  #: lateral extent from the longest strip to the patch edge towards smaller y_w [m]
B2 = 42  #: lateral extent from the longest strip to the patch edge towards larger y_w [m]
#: approach [m] this contact hands over to its wheel's other contacts as it merges into one of
#: them (set by the search; 0 unless it is about to merge): Hertz and Hunt-Crossley take the
#: approach ``DELTA - DELTA_RED`` (:func:`railsim.contact.search.shared_overlap`)
DELTA_RED = 43
NF = 44  #: number of fields

FIELD_NAMES = {
    ACTIVE: "active", Y_W: "y_wheel", Y_R: "y_rail", S_W: "s_wheel", S_R: "s_rail", X: "x", Y: "y",
    Z: "z", GAMMA: "contact_angle", R_ROLL: "rolling_radius", KWX: "k_wheel_x", KWY: "k_wheel_y",
    KRX: "k_rail_x", KRY: "k_rail_y", GAP: "gap", DELTA: "penetration", NX: "n_x", NY: "n_y",
    NZ: "n_z", T1X: "t1_x", T1Y: "t1_y", T1Z: "t1_z", T2X: "t2_x", T2Y: "t2_y", T2Z: "t2_z",
    RX: "r_x", RY: "r_y", RZ: "r_z", GAP_V: "gap_vertical", FN: "normal_force", A: "a", B: "b",
    PMAX: "p_max", XI: "xi", ETA: "eta", PHI: "phi", FX: "Fx", FY: "Fy", MZ: "Mz",
    NSTRIP: "n_strips", AMAX: "a_max", B1: "b1", B2: "b2", DELTA_RED: "merging_approach",
}

# status bits returned by the search
ST_OK = 0
ST_LIFT_LEFT = 1  #: no penetrating contact on the left wheel
ST_LIFT_RIGHT = 2
ST_EDGE = 4  #: a contact lies at the edge of a profile table (out of profile range / derailment)
ST_NAN = 8  #: non-finite input pose

# --- interpenetration regions -------------------------------------------------------------
# The search hands each contact slot's region over in ``reg[side, slot, row, field]``: row 0
# is the region header (RH_* fields), rows 1..n the samples (RG_* fields), taken uniformly in
# the wheel profile coordinate y_w between the region's limits. A region is the part of the
# wheel's trace line (seed 001 eq. (1): the points of the wheel of revolution whose normal has
# no component along the prismatic rail) around the slot's gap minimum where the wheel
# penetrates the rail, bounded by a zero of the vertical gap, or by the ridge (gap maximum)
# that separates it from the neighbouring slot's minimum when the two overlap regions join.
# Positions are in the TRACK frame at the wheelset's station (x lead from yaw, y left, z up).
MAXS_REGION = 121  #: most samples per region (rows 1..MAXS_REGION)

RH_N = 0  #: number of samples (0: no region)
RH_YW_LO, RH_YW_HI = 1, 2  #: wheel profile coordinate limits u_w,lower, u_w,upper [m] (seed 000)
RH_Y_LO, RH_Y_HI = 3, 4  #: track-frame y of the limits [m]
RH_IMAX = 5  #: sample index (1-based row) of the deepest sample
RH_DMAX = 6  #: largest vertical overlap -gap in the region [m]
RH_RIDGE_LO, RH_RIDGE_HI = 7, 8  #: vertical gap at the lower / upper limit [m] (0: zero crossing; < 0: ridge to a neighbour)
RH_NB_LO, RH_NB_HI = 9, 10  #: slot of the neighbour across the lower / upper ridge (-1: none)
RH_DREF = 11  #: reference overlap of the region's virtual penetration (set by the normal model) [m]

RG_YW = 0  #: wheel profile coordinate y_w [m]
RG_WX = 1  #: wheel trace point x relative to the wheelset centre (lead from yaw) [m]
RG_WY, RG_WZ = 2, 3  #: wheel trace point, track frame y, z [m]
RG_WSL = 4  #: slope dz/dy of the wheel trace curve projected on the track y-z plane [-]
RG_RZ = 5  #: rail surface height at y = RG_WY, track frame z [m]
RG_RSL = 6  #: rail slope dz/dy in the track frame [-]
RG_GAP = 7  #: vertical gap RG_WZ - RG_RZ [m] (negative: interpenetration)
RG_SW = 8  #: wheel profile arc length [m]
RG_SR = 9  #: rail profile arc length [m]
RG_KWX = 10  #: wheel curvature in the rolling direction, cos(gamma_w)/r [1/m]
RG_KWY = 11  #: wheel lateral (profile) curvature [1/m], + convex towards the rail
RG_KRY = 12  #: rail lateral (profile) curvature [1/m], + convex towards the wheel
RG_R = 13  #: wheel radius at the sample (distance from the axle) [m]
RG_WYC, RG_WZC = 14, 15  #: wheel trace point relative to the wheelset centre, y, z [m]
NRG = 16

# --- patch strips ---------------------------------------------------------------------------
# Non-elliptic normal models describe each contact's patch by lateral strips in
# ``strips[side, k, field]``; the strips of slot c are rows STRIP0[c] .. STRIP0[c] + n - 1 with
# n = out[side, c, NSTRIP]. Within a strip the pressure is semi-elliptic in the rolling
# direction, p(x) = P0 sqrt(1 - (x - XC)^2 / XL^2). Track frame at the wheelset's station.
MAXSTRIP = 60  #: most strips per contact
STRIP0 = (0, MAXSTRIP, 2 * MAXSTRIP)  #: first strip row of each slot
NSTRIPS_WHEEL = 3 * MAXSTRIP  #: strip rows per wheel (MAXC * MAXSTRIP)

SP_U = 0  #: unrolled lateral coordinate of the strip centre along the surface [m]
SP_W = 1  #: strip width [m]
SP_XL = 2  #: half-length in the rolling direction [m]
SP_XC = 3  #: rolling-direction (track x) position of the strip centre [m]
SP_PY, SP_PZ = 4, 5  #: strip centre on the patch surface, track frame y, z [m]
SP_NY, SP_NZ = 6, 7  #: strip normal, track frame (rail -> wheel)
SP_DELTA = 8  #: rigid penetration of the strip along its normal [m]
SP_P0 = 9  #: peak pressure of the strip [Pa]
SP_FN = 10  #: normal force of the strip [N]
SP_FX, SP_FY = 11, 12  #: creep force of the strip on the wheel along t1 and the strip's t2 [N]
NSP = 13

STRIP_FIELD_NAMES = {SP_U: "u", SP_W: "width", SP_XL: "half_length", SP_XC: "x", SP_PY: "y", SP_PZ: "z",
                     SP_NY: "n_y", SP_NZ: "n_z", SP_DELTA: "penetration", SP_P0: "p0", SP_FN: "normal_force",
                     SP_FX: "Fx", SP_FY: "Fy"}

# --- model codes (the kernels' integer names; railsim.contact.registry maps names to them) ---
N_HERTZ = 0  #: Hertz, elastic penalty (no damping)
N_HUNT_CROSSLEY = 1  #: Hertz stiffness with Hunt-Crossley damping
N_KIK_PIOTROWSKI = 2  #: Kik-Piotrowski, one virtual penetration factor
N_KPEC = 3  #: Kik-Piotrowski with the factor from the local equivalent Hertz ellipse
N_CURVED_PATCH = 4  #: curved contact patch of seed 000 (strips along the mid-surface)

T_KALKER_LINEAR = 0
T_FASTSIM = 1
T_POLACH = 2
T_TABLE = 3  #: creep table from Kalker's exact theory (railsim.contact.creep_table)

#: normal models that need the interpenetration region from the search
REGION_NORMAL_MODELS = (N_KIK_PIOTROWSKI, N_KPEC, N_CURVED_PATCH)

# --- model parameter vector mp -------------------------------------------------------------
M_ESTAR, M_G, M_NU, M_MU, M_E = 0, 1, 2, 3, 4  #: E* [Pa], G [Pa], nu, mu, E [Pa]
M_NORMAL, M_TANGENTIAL = 5, 6  #: model codes
M_BMIN = 7  #: smallest curvature sum used by Hertz [1/m] (conformal contact guard)
M_REGIONS = 8  #: 1.0 when the search must fill the regions
M_NSAMP = 9  #: samples per region
M_N0 = 10  #: first of 8 normal-model parameters
M_T0 = 18  #: first of 8 tangential-model parameters
NM = 26
