<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="Insert">
      <Timeout msec="nan"><Contribute motion="a"/></Timeout>
    </Sequence>
  </BehaviorTree>
</root>
