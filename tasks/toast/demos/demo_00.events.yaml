events:
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 4.35}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 8.75}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 11.45}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 16.25}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 18.85}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 24.0}
