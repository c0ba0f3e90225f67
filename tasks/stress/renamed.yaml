# Stress set 'renamed', written by sparta_bt.stress (regenerate: python -m sparta_bt.stress tasks/stress).
name: stress_renamed
description: The blue cup onto the saucer, then the spoon into it; names change per demonstration, identity is in the features.
demos: {dir: renamed/demos, count: 8, seed: 7400}
generator: {module: sparta_bt.stress, scenario: renamed, switches: {}, decimals: 5}
# Canonical identity names: map a skeleton's objects to them by feature similarity with the
# vectors under 'features' (every demonstration names the objects differently, see 'names').
reference:
  - {objects: [cup_blue], to: right_hand, reference: [right_hand]}
  - {objects: [cup_blue], to: world, reference: [saucer]}
  - {objects: [spoon], to: right_hand, reference: [right_hand]}
  - {objects: [spoon], to: world, reference: [cup_blue]}
# unit vectors per identity (16-D, seed 7401); each demonstration adds noise of norm 0.08
features:
  cup_blue: [0.066819560073, -0.375789328517, -0.043007595467, -0.284341714968, 0.175904681594, 0.367793490351, 0.015451896259, 0.430150995684, -0.238791480155, 0.072354772909, 0.357955314212, -0.251177525147, -0.034234539764, 0.02682945735, 0.394017476483, 0.097540650755]
  cup_red: [-0.035452565513, 0.142851004489, -0.03248419182, -0.244592569543, -0.324355741615, 0.234648212269, -0.035416842762, 0.284343696456, 0.196209875472, 0.235347810179, -0.082979152526, -0.559277507371, -0.247264597183, 0.361999004858, 0.134178808016, 0.22656797471]
  cup_green: [-0.289898297781, 0.18894722572, 0.196742517407, -0.031738559506, -0.206712693593, -0.048734465492, 0.04889829224, 0.524307318885, -0.107765605416, -0.191543978905, 0.319513580063, -0.191516643898, 0.357075811488, 0.396159040605, 0.215947399294, -0.00031767458]
  saucer: [-0.394916009308, -0.339893952312, 0.30293253515, -0.137046330493, 0.314071577218, -0.357896231689, -0.095217465474, 0.366628185389, 0.338082848627, 0.188140447905, -0.178253740271, -0.075423293136, -0.169958668228, 0.020705950265, 0.014391661018, -0.176263024945]
  spoon: [-0.409709308664, 0.158190254507, -0.126644280906, 0.245069593676, 0.093871450342, 0.306701281745, -0.526015122954, 0.132715854729, -0.211314448884, -0.152081910282, -0.1406321082, 0.005132874181, -0.337916381375, 0.077689984652, 0.223805672089, -0.27556247873]
  book: [-0.312080418776, 0.085605179034, -0.238198254351, -0.12775816358, -0.110566913741, -0.388978195137, -0.117256003402, 0.190390789084, -0.118578570728, -0.015212785989, 0.181926058528, 0.21582425805, -0.346419979765, -0.152327414646, 0.194499175527, 0.577650782786]
  left_hand: [-0.536988970467, 0.34183427463, 0.133209497097, -0.140067762318, 0.307929507156, 0.256810177094, 0.226240072126, -0.23463638988, 0.039024732924, 0.428416860997, 0.140221713115, 0.047562841622, 0.074281234978, -0.011081835255, 0.257865327369, 0.106274393431]
  right_hand: [-0.032418903341, 0.116915656681, -0.316302184674, 0.358512620079, 0.629425231408, -0.082914893995, 0.018321465826, 0.204328267171, 0.00323044076, -0.005958632853, -0.088668473041, -0.309510395673, 0.103311540179, 0.243904084439, -0.069347954249, 0.364538495904]
# identity -> name, per demonstration
names:
  demo_00.csv: {cup_blue: cup_1, cup_red: cup_3, cup_green: cup_2, saucer: obj_86a1e9, spoon: obj_fd9ff3, left_hand: left_hand, right_hand: right_hand}
  demo_01.csv: {cup_blue: cup_2, cup_red: cup_1, cup_green: cup_3, saucer: obj_6b9d11, spoon: obj_b194b5, book: obj_14035d, left_hand: left_hand, right_hand: right_hand}
  demo_02.csv: {cup_blue: cup_1, cup_red: cup_3, cup_green: cup_2, saucer: obj_e9bac3, spoon: obj_33e1c8, left_hand: left_hand, right_hand: right_hand}
  demo_03.csv: {cup_blue: cup_1, cup_red: cup_3, cup_green: cup_2, saucer: obj_0e7f45, spoon: obj_76f6b0, left_hand: left_hand, right_hand: right_hand}
  demo_04.csv: {cup_blue: cup_3, cup_red: cup_2, cup_green: cup_1, saucer: obj_d50529, spoon: obj_7a3630, book: obj_c6c79c, left_hand: left_hand, right_hand: right_hand}
  demo_05.csv: {cup_blue: cup_1, cup_red: cup_2, cup_green: cup_3, saucer: obj_b72464, spoon: obj_3909e7, left_hand: left_hand, right_hand: right_hand}
  demo_06.csv: {cup_blue: cup_3, cup_red: cup_1, cup_green: cup_2, saucer: obj_19eb48, spoon: obj_5df6b6, book: obj_de798c, left_hand: left_hand, right_hand: right_hand}
  demo_07.csv: {cup_blue: cup_1, cup_red: cup_2, cup_green: cup_3, saucer: obj_6b410f, spoon: obj_0f7dd5, book: obj_fd630b, left_hand: left_hand, right_hand: right_hand}
# per demonstration: recording rate (Hz) and what was varied
takes:
  demo_00.csv: {rate: 30.0, distractors: [cup_green, cup_red]}
  demo_01.csv: {rate: 20.0, distractors: [cup_green, cup_red, book]}
  demo_02.csv: {rate: 60.0, distractors: [cup_red, cup_green]}
  demo_03.csv: {rate: 60.0, distractors: [cup_red, cup_green]}
  demo_04.csv: {rate: 30.0, distractors: [cup_green, cup_red, book]}
  demo_05.csv: {rate: 20.0, distractors: [cup_red, cup_green]}
  demo_06.csv: {rate: 30.0, distractors: [cup_green, cup_red, book]}
  demo_07.csv: {rate: 20.0, distractors: [cup_green, cup_red, book]}
