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
  cup_blue: [0.06681956, -0.37578933, -0.0430076, -0.28434171, 0.17590468, 0.36779349, 0.0154519, 0.430151, -0.23879148, 0.07235477, 0.35795531, -0.25117753, -0.03423454, 0.02682946, 0.39401748, 0.09754065]
  cup_red: [-0.03545257, 0.142851, -0.03248419, -0.24459257, -0.32435574, 0.23464821, -0.03541684, 0.2843437, 0.19620988, 0.23534781, -0.08297915, -0.55927751, -0.2472646, 0.361999, 0.13417881, 0.22656797]
  cup_green: [-0.2898983, 0.18894723, 0.19674252, -0.03173856, -0.20671269, -0.04873447, 0.04889829, 0.52430732, -0.10776561, -0.19154398, 0.31951358, -0.19151664, 0.35707581, 0.39615904, 0.2159474, -0.00031767]
  saucer: [-0.39491601, -0.33989395, 0.30293254, -0.13704633, 0.31407158, -0.35789623, -0.09521747, 0.36662819, 0.33808285, 0.18814045, -0.17825374, -0.07542329, -0.16995867, 0.02070595, 0.01439166, -0.17626302]
  spoon: [-0.40970931, 0.15819025, -0.12664428, 0.24506959, 0.09387145, 0.30670128, -0.52601512, 0.13271585, -0.21131445, -0.15208191, -0.14063211, 0.00513287, -0.33791638, 0.07768998, 0.22380567, -0.27556248]
  book: [-0.31208042, 0.08560518, -0.23819825, -0.12775816, -0.11056691, -0.3889782, -0.117256, 0.19039079, -0.11857857, -0.01521279, 0.18192606, 0.21582426, -0.34641998, -0.15232741, 0.19449918, 0.57765078]
  left_hand: [-0.53698897, 0.34183427, 0.1332095, -0.14006776, 0.30792951, 0.25681018, 0.22624007, -0.23463639, 0.03902473, 0.42841686, 0.14022171, 0.04756284, 0.07428123, -0.01108184, 0.25786533, 0.10627439]
  right_hand: [-0.0324189, 0.11691566, -0.31630218, 0.35851262, 0.62942523, -0.08291489, 0.01832147, 0.20432827, 0.00323044, -0.00595863, -0.08866847, -0.3095104, 0.10331154, 0.24390408, -0.06934795, 0.3645385]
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
