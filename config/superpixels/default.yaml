method: planes
