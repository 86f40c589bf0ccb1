<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="Insert">
      <ConfigMotion fields='json:{"k_3": 0.0, "v_max": 0}'/>
    </Sequence>
  </BehaviorTree>
</root>
