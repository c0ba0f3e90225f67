events:
  - {"type": "add", "objects": ["fork"], "to": "left_hand", "t": 1.85}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 4.45}
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 5.05}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 8.0}
