events:
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 1.766667}
  - {"type": "add", "objects": ["fork"], "to": "left_hand", "t": 2.45}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 5.233333}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 6.4}
