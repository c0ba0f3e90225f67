events:
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 4.1}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 9.0}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 11.65}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 18.05}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 21.2}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 25.4}
