"""The tree layer: typed ports (ports), the nodes (nodes), skeleton to tree (compile), files (xml)."""
