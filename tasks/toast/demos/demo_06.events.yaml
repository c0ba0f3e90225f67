events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 8.3}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 12.45}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 18.95}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 24.35}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 27.35}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 32.3}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 35.35}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 39.65}
