events:
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 2.133333}
  - {"type": "add", "objects": ["fork"], "to": "left_hand", "t": 3.0}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 5.533333}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 6.566667}
