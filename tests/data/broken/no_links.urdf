<?xml version="1.0"?>
<!-- deliberately broken test model: a <robot> with no links -->
<robot name="no_links">
</robot>
