events:
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 4.05}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 8.95}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 11.55}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 18.0}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 21.3}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 25.5}
