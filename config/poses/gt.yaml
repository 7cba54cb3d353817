method: gt
