<?xml version="1.0"?>
<!DOCTYPE root [<!ENTITY xxe SYSTEM "file:///etc/passwd">]>
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="Insert">
      <Contribute motion="&xxe;"/>
    </Sequence>
  </BehaviorTree>
</root>
