tree: &t [*t]
