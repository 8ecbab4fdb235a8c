# fovea::instruments — filled by its issue.
